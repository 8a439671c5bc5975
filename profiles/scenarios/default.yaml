# The paper's user test (section 3.2), one user: two milk bottles and a cookie box on the floor about
# 3 m from the sensor, which sits on the wheeled base 0.7 m above the floor. The user waves, points at
# the cookie box, answers the robot's question with a nod, and shakes the head at the end.
sensor_height_m: 0.7   # m
duration_s: 20         # s
seed: 1
person: {height_m: 1.72, x: -0.6, z: 2.2}   # m; standing left of the objects, facing the sensor
objects:
  - {kind: bottle, x: -0.15, z: 3.0}
  - {kind: bottle, x: 0.10, z: 3.1}
  - {kind: box, x: 0.45, z: 3.0}
screenplay:
  - {at_s: 1.0, do: wave}
  - {at_s: 5.0, do: point, object: 2, arm: right}
  - {at_s: 10.0, do: nod}        # the answer to "is it the biggest one?", asked after the point
  - {at_s: 15.0, do: shake}
