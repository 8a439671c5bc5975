# The paper's deployment (DESIGN.md section 3): the kinect laptop reads the sensor and does the
# vision; the robot laptop drives the Wifibot and the NAO. DDS over UDP between them, unicast to
# the two addresses (multicast off), shared memory within each laptop when its RouDi runs.
#   on the kinect laptop: deixis run profiles/two-laptops.yaml --process kinect
#   on the robot laptop:  deixis run profiles/two-laptops.yaml --process robot
extends: hri.yaml
name: two-laptops
hosts:
  kinect-laptop: {address: 10.42.0.1}
  robot-laptop: {address: 10.42.0.2}
processes:
  kinect: {host: kinect-laptop}
  robot: {host: robot-laptop}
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
  system: deixis
  shared_memory: true
executor:
  mode: threaded
  trace: true
  seed: 1
