# The simulated graph on a short scenario, with a depth image every 10 s: the profile of the
# stored replay capture. `deixis record tests/replay/sim_short.yaml --fast --out
# tests/replay/sim_short.mcap` makes it again (README: "Replay tests").
extends: ../../profiles/sim.yaml
name: sim_short
operators:
  ingest:
    params:
      scenario: short.yaml
      depth_rate_hz: 0.1
      truth: ""
  actuation:
    params:
      speech_out: none
