# The paper's deployment (DESIGN.md section 3) as two processes of this one machine: `kinect`
# runs the sensor side and the vision (ingest, features, DTW bank, pointing, segmentation),
# `robot` the dialogue, speech and the robots. The topics between them go over Cyclone DDS:
# shared memory when iceoryx's RouDi runs (`iox-roudi`), else loopback UDP (one warning says so).
#   deixis run profiles/two-processes.yaml --process robot &
#   deixis run profiles/two-processes.yaml --process kinect
extends: hri.yaml
name: two-processes
hosts:
  local: {address: 127.0.0.1}
processes:
  kinect: {host: local}
  robot: {host: local}
placement: {default: kinect}
operators:
  ingest:
    params:
      source: sim                  # as sim.yaml: the simulated user test of scenarios/default.yaml
      scenario: scenarios/default.yaml
      depth_rate_hz: 5
      truth: ../out/ground_truth.json
  dialogue: {process: robot}
  actuation:
    process: robot
    params:
      speech_out: auto
      speech_dir: ../out/speech
  speech: {process: robot}
transport:
  domain: 7
  system: deixis        # topic-name prefix: two systems side by side never hear each other
  shared_memory: true
executor:
  mode: threaded
  trace: true
  seed: 1
