# The simulated users' population, written by `deixis gesture-stats --population`; a test
# re-derives it from the recordings. Each figure: mean and sd across subjects.
provenance: "deixis gesture-stats over hr2i_hupba, utkinect_action3d, msr_action3d, TestSequence (453 sequences)"
wave_s: {mean: 3.8873, sd: 2.6545}
wave_hz: {mean: 0.7928, sd: 0.3000}
wave_half_swings: {mean: 4.8253, sd: 1.1176}
bent_swing_rad: {mean: 1.3624, sd: 0.3690}
straight_swing_rad: {mean: 1.4651, sd: 0.3991}
straight_centre_rad: {mean: 0.3251, sd: 0.2039}
nod_s: {mean: 3.0883, sd: 0.7269}
nod_hz: {mean: 0.7306, sd: 0.2004}
nod_face_deg: {mean: 35.3020, sd: 10.3251}
shake_s: {mean: 3.0167, sd: 0.3478}
shake_hz: {mean: 1.0791, sd: 0.1916}
shake_face_deg: {mean: 74.7580, sd: 7.5973}
point_hold_s: {mean: 1.4819, sd: 0.6362}
point_elbow_rad: {mean: 2.8006, sd: 0.1234}
point_hand_hip_m: {mean: 0.5770, sd: 0.1220}
bent_hand_m: {mean: 0.5480, sd: 0.1785}
bent_rise: {mean: 0.3458, sd: 0.1903}
nod_half_swings: {mean: 4.1500, sd: 0.5508}
shake_half_swings: {mean: 6.3000, sd: 1.1832}
straight_arm_share: 0.1289
two_handed_share: 0.3778
bent_outward_first_share: 0.2933
straight_outward_first_share: 0.8440
