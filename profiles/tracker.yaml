# The whole graph in one process, fed by a body tracker outside deixis: any program that links the
# tracker bridge (deploy/tracker/deixis_tracker.h, docs/tracker.md) and publishes on this system's
# DDS domain. The tracker's joints come in its own layout (Kinect v1 or v2, Azure Kinect / Orbbec,
# COCO-17, MediaPipe) and rate; depth_ingest resamples them onto 30 Hz by the tracker's time stamps
# and says "sensor lost" when the tracker falls silent.
#   deixis run profiles/tracker.yaml &
#   build/tests/live/replay_tracker --format hupba ../shared/data/hr2i_hupba/HuPBA_seqs10.csv --domain 9
extends: hri.yaml
name: tracker
hosts:
  local: {address: 127.0.0.1}
processes:
  main: {host: local}
placement: {default: main}
# Topics written from outside the graph: the bridge's defaults.
external:
  tracker.body: {type: BodyFrame, host: local}
  tracker.depth: {type: DepthFrame, host: local}
operators:
  ingest:
    params:
      source: external
      rate_hz: 30          # Hz; the stream the recognisers get, whatever the tracker's rate
      max_gap_ms: 1000     # ms; a longer pause of the tracker is not interpolated over
      lost_after_ms: 500   # ms without a tracker frame: "sensor lost"
    inputs:
      # A tracker at 30 Hz, or down to 7 Hz: 300 ms without a frame is a missed period.
      tracker_body: {topic: tracker.body, period_ms: 300, queue: 64, policy: keep_last}
      tracker_depth: {topic: tracker.depth, queue: 2, policy: keep_last}
  # The resampled stream comes in bursts (a 15 Hz tracker gives two frames at a time; a pause up to
  # max_gap_ms is interpolated over when the tracker is back): the recognisers take every frame,
  # and the ingest waits for them rather than drop one (they cost microseconds a frame).
  features:
    inputs:
      body: {queue: 64, policy: block}
  dtw:
    inputs:
      features: {queue: 64, policy: block}
  pointing:
    inputs:
      features: {queue: 64, policy: block}
transport:
  domain: 9
  system: deixis
  shared_memory: true
executor:
  mode: threaded
  trace: true
  seed: 1
