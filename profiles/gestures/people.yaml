# deixis gesture parameters and reference models, written by `deixis train`
provenance: deixis train --data ../shared/data/hr2i_hupba ../shared/data/utkinect_action3d ../shared/data/msr_action3d ../shared/data/hr2i_extras/TestSequence (453 sequences), models from ../shared/data/hr2i_extras
max_gap_frames: 15
merge_gap_frames: 10
wave:
  mu: 8
  alpha: 0.300000012
  normalize: false
  method: swings
  swings: {amplitude_m: 0.279999971, min_swings: 2, max_swing_frames: 45, min_height_m: 0, dominance: 1, arc_min_height_m: 0.300000012, forward_dominance: 1, arc_dominance: 1, sweep_min_height_m: -0.349999994, sweep_dominance: 3, odd_swings: 1, retrace: 0.150000006, continue_factor: 1.5, lowered_ends: 0, motion_bounds: 1, mirror_min_height_m: 0.200000003, other_hand_max: 0.25}
  source: {path: ../../../shared/data/hr2i_extras/HelloModel/HelloModel.csv, begin: 0, end: 0}
face: {method: swings, every_f: 1, threshold_deg: 10}
nod:
  mu: 8
  swings: {amplitude_deg: 2, min_swings: 2, max_swing_frames: 45, dominance: 3, median: 1}
  signal: head
  source: {path: ../../../shared/data/hr2i_extras/YesFacialModel/YesFacialModel.csv, begin: 0, end: 0}
negate:
  mu: 8
  swings: {amplitude_deg: 24, min_swings: 2, max_swing_frames: 45, dominance: 3, median: 3}
  source: {path: ../../../shared/data/hr2i_extras/NoFacialModel/NoFacialModel.csv, begin: 0, end: 0}
point: {min_hand_hip_m: 0.400000006, min_elbow_rad: 2.04999995, frames: 15, max_rise_deg: 20, min_elevation_deg: 30, hold_radius_m: 0.100000001, gap_frames: 10, one_arm: true, from_rest_frames: 180, other_rest_m: 0.25, rest_m: 0.25, still_m: 0.100000001, still_frames: 60, max_hand_step_m: 0.0399999991}
