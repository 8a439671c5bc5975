# The deixis graph, declared once (DESIGN.md section 3). Deployment profiles extend it and only
# place and tune its operators. This is the part of the graph that is built so far: the sensor side
# the skeleton features (paper 2.1.1) and the DTW bank (2.1.2); pointing, segmentation, dialogue
# and actuation join it as they land.
name: hri
operators:
  # The sensor side: plays a Kinect v2 recording of the paper's authors as a live 30 Hz stream.
  ingest:
    type: depth_ingest
    params:
      source: recording
      # HuPBA sequence 10 (user 2): a point, a head shake, a nod and a wave.
      path: ../../shared/data/hr2i_hupba/HuPBA_seqs10.csv
      rate_hz: 30          # Hz, the Kinect v2 body frame rate
    outputs: {body: body, depth: depth}

  # Paper 2.1.1: wave and point features of both arms, the facial features of eq. 1 (F and D
  # from the trained parameters) and the raw head angles.
  features:
    type: skeleton_features
    params:
      gestures: gestures/hupba.yaml    # trained by `deixis train --face-method swings` on HuPBA users 2-5
    inputs:
      # 30 Hz expected: three missing frames in a row (100 ms of silence) is a lost sensor.
      body: {topic: body, period_ms: 100, queue: 8, policy: keep_last}
    outputs: {features: features}
    budget_ms: 2           # ms per frame; the features cost microseconds

  # Paper 2.1.2: the dynamic gestures (wave with either arm by streaming DTW; nod and head shake by
  # the head-swing detector, our replacement for eq. 1 + DTW, see README's method section).
  dtw:
    type: dtw_bank
    params:
      gestures: gestures/hupba.yaml
    inputs:
      features: {topic: features, period_ms: 100, queue: 8, policy: keep_last}
    outputs: {gestures: gestures}
    budget_ms: 2           # ms per frame; the whole bank costs about a microsecond
