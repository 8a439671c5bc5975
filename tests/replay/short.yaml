# A short simulated user test for the stored replay capture (tests/replay/sim_short.mcap): the
# user waves, points at the cookie box and answers the robot's question with a nod; the stream
# ends at 16 s (the robot goes on: the run ends when it has shown the box).
sensor_height_m: 0.7
duration_s: 16
seed: 3
person: {height_m: 1.72, x: -1.3, z: 2.4}
objects:
  - {kind: bottle, x: 0.02, z: 3.0}    # 0.33 m from the box: both within the 0.55 m of a point at the box
  - {kind: box, x: 0.35, z: 3.05}
user:
  answers: gesture
  reaction_s: 0.6
screenplay:
  - {at_s: 0.5, do: wave}
  - {at_s: 4.0, do: point, object: 1, arm: right}
