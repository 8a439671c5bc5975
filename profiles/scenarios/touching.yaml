# Objects that touch (issue #13): the user points at one of three cans standing in a row, touching,
# beside a milk bottle against the cookie box. The paper's Euclidean clustering sees the row as one
# object and the bottle and box as another; the organized segmentation separates all five, so the
# dialogue's "the biggest?" and "left or right?" questions are about real, separate objects.
sensor_height_m: 0.7   # m
duration_s: 60         # s; at most: the stream ends 3 s after the user's last gesture
seed: 3
person: {height_m: 1.68, x: -1.3, z: 2.4}   # m; beside the objects, facing the sensor
objects:
  - {kind: can, x: -0.166, z: 3.0}     # three cans 6.6 cm across, centres 6.6 cm apart: touching
  - {kind: can, x: -0.100, z: 3.0}
  - {kind: can, x: -0.034, z: 3.0}
  - {kind: bottle, x: 0.26, z: 3.12}   # 8 cm deep, against the front of the box (z 3.16 to 3.22)
  - {kind: box, x: 0.30, z: 3.19}
user:
  answers: gesture     # nod = yes, shake = no
  reaction_s: 0.8      # s
screenplay:
  - {at_s: 1.0, do: wave}
  - {at_s: 5.0, do: point, object: 1, arm: right}    # the middle can
  - {after_done_s: 1.5, do: nod}
