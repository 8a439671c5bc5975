# The short simulated user test as profiles/two-laptops.yaml deploys it, on two "laptops" that the
# test makes as network namespaces joined by a veth pair (tests/transport/two_hosts_test.sh).
extends: ../../profiles/two-laptops.yaml
name: two_hosts
hosts:
  kinect-laptop: {address: 10.77.0.1}
  robot-laptop: {address: 10.77.0.2}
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
  domain: 27
