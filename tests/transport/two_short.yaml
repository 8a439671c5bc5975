# The short simulated user test of the replay capture (tests/replay/short.yaml) split over two
# processes of this machine as profiles/two-processes.yaml places them.
extends: ../../profiles/two-processes.yaml
name: two_short
operators:
  ingest:
    params:
      scenario: ../replay/short.yaml
      depth_rate_hz: 0.1
      truth: ""
  actuation:
    params:
      speech_out: none
transport:
  domain: 17
