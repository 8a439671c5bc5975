// Scenario files for the simulated sensor (profiles/scenarios/*.yaml): where the sensor, the person
// and the objects are, and what the person does when.
//
//   sensor_height_m: 0.7          # the Kinect on the wheeled base
//   duration_s: 30
//   seed: 1
//   person: {height_m: 1.72, x: -0.5, z: 2.2}
//   objects:                      # on the floor, camera space x and z (m)
//     - {kind: bottle, x: -0.2, z: 3.0}
//     - {kind: box, x: 0.3, z: 3.0}
//   user:                         # optional: how they behave (defaults: the recordings' means)
//     answers: gesture            # gesture (nod = yes, shake = no), voice, or none
//     reaction_s: 0.8             # from the end of the robot's question to the answer
//     voice: {pitch: 50, wpm: 160}        # espeak-ng's, for voiced answers
//     aim_deg: {elevation: 1.0, azimuth: -0.5, overshoot_m: 0.1}   # personal pointing bias
//     style: {wave_s: 2.2, wave_hz: 1.0, ...}    # sim_body.h Defaults
//   screenplay:
//     - {at_s: 1, do: wave}
//     - {at_s: 5, do: point, object: 1, arm: right}
//     - {after_done_s: 1.5, do: nod}       # counted from the end of the robot's task
//     - {at_s: 12, do: nod}
#pragma once

#include <string>
#include <vector>

#include "graph/status.h"
#include "operators/simulator/sim_body.h"
#include "operators/simulator/sim_user.h"
#include "operators/simulator/synthetic_scene.h"

namespace deixis::sim {

struct SceneObject {
  std::string kind;  // bottle (8 x 25 x 8 cm), box (20 x 30 x 6 cm, a cookie box) or can (6.6 cm
                     // across, 12 cm high: upright cylinder)
  float x = 0, z = 0;
};

struct Scenario {
  float sensor_height_m = 0.7f;
  double duration_s = 30;
  uint64_t seed = 1;
  Person person;
  std::vector<SceneObject> objects;
  std::vector<Gesture> screenplay;  // at fixed times
  std::vector<Gesture> after_done;  // start_s counted from the end of the robot's task
  int meant_object = -1;            // the object of the (last) point
  UserParams user;
  Defaults style;
  int voice_pitch = 50, voice_wpm = 160;
  std::vector<seg::Box> Boxes() const;                   // the bottles and boxes, on the floor
  std::vector<seg::Cylinder> Cylinders() const;          // the cans, on the floor
  std::vector<Eigen::Vector3f> ObjectPositions() const;  // footprint centres, on the floor
  double LastScriptedEnd()
      const;  // when the last fixed-time step ends (with the style's durations)
};

// A malformed file fails with FILE:LINE: what.
Status ReadScenario(const std::string& path, Scenario* out);

}  // namespace deixis::sim
