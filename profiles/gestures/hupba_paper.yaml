# deixis gesture parameters and reference models, written by `deixis train`
provenance: deixis train --data ../shared/data/hr2i_hupba (20 sequences), models from ../shared/data/hr2i_extras
max_gap_frames: 15
merge_gap_frames: 10
wave:
  mu: 4.5
  alpha: 0.300000012
  normalize: false
  method: dtw
  swings: {amplitude_m: 0.100000001, min_swings: 2, max_swing_frames: 30, min_height_m: -0.100000001, dominance: 1, arc_min_height_m: 0.300000012, forward_dominance: 0.5, arc_dominance: 0, sweep_min_height_m: -0.349999994, sweep_dominance: 0, odd_swings: 0, retrace: 0, continue_factor: 1, lowered_ends: 0, motion_bounds: 0, mirror_min_height_m: 1}
  source: {path: ../../../shared/data/hr2i_extras/HelloModel/HelloModel.csv, begin: 0, end: 0}
face: {method: paper, every_f: 4, threshold_deg: 10}
nod:
  mu: 7
  swings: {amplitude_deg: 6, min_swings: 2, max_swing_frames: 20, dominance: 1.5, median: 1}
  signal: head
  source: {path: ../../../shared/data/hr2i_extras/YesFacialModel/YesFacialModel.csv, begin: 0, end: 0}
negate:
  mu: 7
  swings: {amplitude_deg: 6, min_swings: 2, max_swing_frames: 20, dominance: 1.5, median: 1}
  source: {path: ../../../shared/data/hr2i_extras/NoFacialModel/NoFacialModel.csv, begin: 0, end: 0}
point: {min_hand_hip_m: 0.349999994, min_elbow_rad: 2.0999999, frames: 25, max_rise_deg: 20, min_elevation_deg: 0, hold_radius_m: 0, gap_frames: 0, one_arm: false, max_hand_step_m: 0.0399999991}
