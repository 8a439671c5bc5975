# The deixis graph, declared once (DESIGN.md section 3). Deployment profiles extend it and only
# place and tune its operators. This is the part of the graph that is built so far: the sensor side
# the skeleton features (2.1.1), the DTW bank (2.1.2), pointing (2.1.3-2.1.4), the objects near the
# pointed location (2.1.5), the dialogue and the (simulated) robots (2.2).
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
    # Only the simulated user (source: sim) listens to the robot, to answer its questions and to go
    # on once it is done; a recording or a real sensor ignores these.
    inputs:
      questions: {topic: dialogue.questions, back_edge: true, queue: 4, policy: keep_last}
      commands: {topic: robot.commands, back_edge: true, queue: 32, policy: keep_last}
      status: {topic: robot.status, back_edge: true, queue: 64, policy: keep_last}
      decisions: {topic: dialogue.decisions, back_edge: true, queue: 4, policy: keep_last}
    outputs: {body: body, depth: depth, audio: audio, truth: sim.truth}

  # Paper 2.1.1: wave and point features of both arms, the facial features of eq. 1 (F and D
  # from the trained parameters) and the raw head angles.
  features:
    type: skeleton_features
    params:
      gestures: gestures/people.yaml   # trained by `deixis train --face-method swings --wave-method swings` over all four populations (README)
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
      gestures: gestures/people.yaml
    inputs:
      features: {topic: features, period_ms: 100, queue: 8, policy: keep_last}
    outputs: {gestures: gestures}
    budget_ms: 2           # ms per frame; the whole bank costs about a microsecond

  # Paper 2.1.3-2.1.4: the static pointing gesture and where on the floor it points.
  pointing:
    type: pointing_estimator
    params:
      gestures: gestures/people.yaml
      backward_m: 0.10     # m; users point beyond the object (paper 2.1.4)
      average_frames: 10   # frames; the arm joints averaged, as in the paper
    inputs:
      features: {topic: features, period_ms: 100, queue: 8, policy: keep_last}
      # The floor comes from the segmenter, which in turn waits for a target: a declared loop.
      floor: {topic: floor, back_edge: true, queue: 2, policy: keep_last}
    outputs: {gestures: gestures.point, target: pointing.target}
    budget_ms: 2

  # Paper 2.1.4-2.1.5: floor calibration and the objects near the pointed location.
  segmenter:
    type: cluster_segmenter
    params:
      radius_m: 0.55             # m; the paper's r
      method: organized          # depth jumps and concave creases on the depth grid separate touching objects (euclidean: the paper's)
      cluster_tolerance_m: 0.03  # m; d_th of the paper's Euclidean clustering, when method: euclidean
      max_tilt_deg: 15           # deg; a floor normal further from the sensor's y axis is not the floor
    inputs:
      depth: {topic: depth, queue: 2, policy: keep_last}   # only the latest image matters
      target: {topic: pointing.target, queue: 4, policy: keep_last}
    outputs: {floor: floor, objects: objects}
    budget_ms: 30          # ms; a calibration frame, far more than a crop-and-cluster

  # Paper 2.1.5: yes/no answers by voice, recognised by pocketsphinx (US English, two-word grammar).
  speech:
    type: speech_input
    params:
      min_confidence: 0.0      # every yes/no hypothesis counts; the grammar knows only these words
    inputs:
      audio: {topic: audio, queue: 4, policy: keep_last}
    outputs: {answers: dialogue.answers}
    budget_ms: 500         # ms per utterance; pocketsphinx decodes a second of speech in ~0.1 s

  # Paper 2.1.5 and 2.2: answers gestures, asks yes/no questions, picks the object.
  dialogue:
    type: dialogue
    params:
      biggest_ratio: 1.5       # "the biggest?" when silhouette areas differ by this much
      answer_timeout_s: 8      # s from the end of the question; asked again once, then given up
      search_timeout_s: 10     # s; no candidates by then: "I cannot see anything there"
      approach_m: 0.6          # m; the base stops this far short of the pointed location
      engaged_s: 30            # s after a wave or an exchange; a later point: "shall I look over there?"
    inputs:
      gestures: {topic: gestures, queue: 8, policy: keep_last}
      targets: {topic: pointing.target, queue: 4, policy: keep_last}
      objects: {topic: objects, queue: 4, policy: keep_last}
      status: {topic: robot.status, back_edge: true, queue: 16, policy: keep_last}
      answers: {topic: dialogue.answers, queue: 4, policy: keep_last}
    outputs: {commands: robot.commands, questions: dialogue.questions, decisions: dialogue.decisions}
    budget_ms: 1

  # Paper 2.2: the Wifibot and the NAO, simulated with realistic timings.
  actuation:
    type: actuation
    params:
      backend: sim
      max_goal_distance_m: 6     # m; safety: further goals are refused
      max_base_speed_m_s: 0.4    # m/s; safety
    inputs:
      commands: {topic: robot.commands, queue: 32, policy: block}
    outputs: {status: robot.status}
    budget_ms: 10          # ms; espeak-ng is started beside the graph (about a millisecond), never waited for

deadlines:
  end_to_end:
    # The paper answers in under two seconds; the robot's first command should leave far sooner.
    - {name: gesture_to_response, from: gestures, to: robot.commands, budget_ms: 300}
    - {name: point_to_response, from: pointing.target, to: robot.commands, budget_ms: 300}
    - {name: spoken_answer_to_response, from: dialogue.answers, to: robot.commands, budget_ms: 300}
