# The paper's user test (section 3.2), one user: two milk bottles and a cookie box on the floor about
# 3 m from the sensor, which sits on the wheeled base 0.7 m above the floor. The user waves, points at
# the cookie box, answers the robot's question (truthfully, with a nod or a head shake, once the
# robot has finished asking), and once the robot has shown the object, nods and shakes the head.
sensor_height_m: 0.7   # m
duration_s: 90         # s; at most: the stream ends 3 s after the user's last gesture
seed: 1
person: {height_m: 1.72, x: -1.3, z: 2.4}   # m; 1.5 m to the objects' side, facing the sensor
objects:
  - {kind: bottle, x: -0.25, z: 3.0}
  - {kind: bottle, x: 0.05, z: 3.2}
  - {kind: box, x: 0.35, z: 3.05}
user:
  answers: gesture     # gesture (nod = yes, shake = no), voice (espeak-ng, recognised by pocketsphinx) or none
  reaction_s: 0.8      # s; from the end of the robot's question to the start of the answer
screenplay:
  - {at_s: 1.0, do: wave}
  - {at_s: 5.0, do: point, object: 2, arm: right}
  - {after_done_s: 1.5, do: nod}     # s after the robot has shown the object
  - {after_done_s: 6.0, do: shake}
