# profiles/robot.yaml over the robot's two laptops (the paper's deployment, DESIGN.md section 3):
# the kinect laptop runs the tracker (through the bridge), the ingest and the vision; the robot
# laptop the dialogue and the robots' ROS 2 backend. DDS over UDP between them (unicast to the two
# addresses), shared memory within each laptop when its RouDi runs (`deixis deploy`). The
# operators' settings are robot.yaml's (profile_test checks that they stay the same).
#   on the kinect laptop: deixis deploy profiles/robot-laptops.yaml --host kinect-laptop
#   on the robot laptop:  deixis deploy profiles/robot-laptops.yaml --host robot-laptop
extends: hri.yaml
name: robot-laptops
hosts:
  kinect-laptop: {address: 10.42.0.1}
  robot-laptop: {address: 10.42.0.2}
processes:
  kinect: {host: kinect-laptop}
  robot: {host: robot-laptop}
placement: {default: kinect}
external:
  tracker.body: {type: BodyFrame, host: kinect-laptop}
  tracker.depth: {type: DepthFrame, host: kinect-laptop}
operators:
  ingest:
    params:
      source: external
      rate_hz: 30
      max_gap_ms: 1000
      lost_after_ms: 500
      microphone: default          # the sound server's default source (the Kinect's array); `pactl list short sources`
      voice_start_db: 12           # dB over the room's noise floor is voice
      voice_hangover_ms: 200       # ms without voice ends an utterance
    inputs:
      tracker_body: {topic: tracker.body, period_ms: 300, queue: 64, policy: keep_last}
      tracker_depth: {topic: tracker.depth, queue: 2, policy: keep_last}
  features:
    inputs:
      body: {queue: 64, policy: block}
  dtw:
    inputs:
      features: {queue: 64, policy: block}
  pointing:
    inputs:
      features: {queue: 64, policy: block}
  dialogue: {process: robot}
  speech: {process: robot}
  actuation:
    process: robot
    params:
      backend: ros2
      ros2_domain: 0               # ROS_DOMAIN_ID of the robot's ROS 2 nodes
      ros2_cmd_vel: cmd_vel        # the base driver's topics (rt/ is added on the wire)
      ros2_odom: odom
      ros2_speech: speech          # naoqi_driver's text-to-speech (std_msgs/String)
      max_base_speed_m_s: 0.4      # m/s
      base_accel_m_s2: 0.5         # m/s²
      max_turn_rad_s: 1.0          # rad/s
      goal_tolerance_m: 0.05       # m
      odom_timeout_ms: 100         # ms; older odometry stops the base
      speech_out: none             # the humanoid speaks; the laptop stays silent
deadlines:
  end_to_end:   # hri.yaml's, and the microphone's: the end of the voice to its answer
    - {name: gesture_to_response, from: gestures, to: robot.commands, budget_ms: 300}
    - {name: point_to_response, from: pointing.target, to: robot.commands, budget_ms: 300}
    - {name: spoken_answer_to_response, from: dialogue.answers, to: robot.commands, budget_ms: 300}
    - {name: voice_end_to_answer, from: audio, to: dialogue.answers, budget_ms: 300}
transport:
  domain: 9
  system: deixis
  shared_memory: true
executor:
  mode: threaded
  trace: true
  seed: 1
