# The robot, live: skeletons (and depth images) from the body tracker the robot has, fed through
# the tracker bridge (docs/tracker.md); a wheeled base driven the ROS 2 way (geometry_msgs/Twist on
# cmd_vel, closed loop on nav_msgs/Odometry from odom) and the humanoid's text-to-speech on
# `speech` (docs/robot.md); spoken answers from the microphone through the sound server (PulseAudio
# or PipeWire's Pulse service), not heard while the robot itself speaks. One process;
# profiles/robot-laptops.yaml splits it over the two.
#   deixis run profiles/robot.yaml           # then start the tracker, and the base's ROS 2 driver
extends: hri.yaml
name: robot
hosts:
  local: {address: 127.0.0.1}
processes:
  main: {host: local}
placement: {default: main}
external:
  tracker.body: {type: BodyFrame, host: local}
  tracker.depth: {type: DepthFrame, host: local}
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
  actuation:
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
