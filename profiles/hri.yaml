# The deixis graph, declared once (DESIGN.md section 3). Deployment profiles extend it and only
# place and tune its operators. This is the part of the graph that is built so far: the sensor side
# and the skeleton features (paper 2.1.1); the DTW bank, pointing, segmentation, dialogue and
# actuation join it as they land.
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

  # Paper 2.1.1: wave and point features of both arms and the facial features of eq. 1.
  features:
    type: skeleton_features
    params:
      normalize_wave_distance: false   # the paper's δw, in metres
      face_every_f: 1                  # frames; F of eq. 1
      face_threshold_deg: 10           # degrees; D of eq. 1
    inputs:
      # 30 Hz expected: three missing frames in a row (100 ms of silence) is a lost sensor.
      body: {topic: body, period_ms: 100, queue: 8, policy: keep_last}
    outputs: {features: features}
    budget_ms: 2           # ms per frame; the features cost microseconds
