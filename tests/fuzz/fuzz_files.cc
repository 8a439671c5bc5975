// The other readers of outside files; the first byte picks one: scenario (YAML), gesture
// parameters (YAML), WAV, PCD, depth TIFF, a HuPBA skeleton CSV and its labels, UTKinect joints,
// MSR Action3D skeletons, the simulated population.
#include <string>

#include "operators/cloud_io/cloud_io.h"
#include "operators/datasets/datasets.h"
#include "operators/datasets/hr2i_reader.h"
#include "operators/datasets/kinect_v1_readers.h"
#include "operators/gestures/gesture_params.h"
#include "operators/simulator/scenario.h"
#include "operators/simulator/sim_body.h"
#include "operators/speech/speech.h"
#include "tests/fuzz/fuzz_util.h"

using deixis::fuzz::WriteInput;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t which = data[0] % 10;
  ++data;
  --size;
  switch (which) {
    case 0: {
      deixis::sim::Scenario s;
      (void)deixis::sim::ReadScenario(WriteInput("in_scenario.yaml", data, size), &s);
      break;
    }
    case 1: {
      deixis::gestures::GestureParams p;
      (void)deixis::gestures::ReadGestureParams(WriteInput("in_params.yaml", data, size), &p);
      break;
    }
    case 2: {
      deixis::speech::Audio a;
      if (deixis::speech::ReadWav(WriteInput("in.wav", data, size), &a).ok())
        (void)deixis::speech::Resample(a.samples, a.rate, 16000);
      break;
    }
    case 3: {
      deixis::ingest::Cloud c;
      (void)deixis::ingest::LoadPcd(WriteInput("in.pcd", data, size), &c);
      break;
    }
    case 4: {
      deixis::ingest::DepthImage d;
      (void)deixis::ingest::LoadDepthTiff(WriteInput("in.tiff", data, size), &d);
      break;
    }
    case 5: {
      deixis::ingest::Recording r;
      (void)deixis::ingest::ReadHr2iRecording(WriteInput("in_skeleton.csv", data, size), &r);
      break;
    }
    case 6: {
      std::string subject;
      std::vector<deixis::ingest::Interval> labels;
      std::vector<std::string> warnings;
      (void)deixis::ingest::ReadHr2iGroundTruth(WriteInput("in_labels.csv", data, size), &subject,
                                                &labels, &warnings);
      break;
    }
    case 7: {
      deixis::ingest::Recording r;
      int first = 0;
      (void)deixis::ingest::ReadUtKinectJoints(WriteInput("joints_s01_e01.txt", data, size), &r,
                                               &first);
      break;
    }
    case 8: {
      deixis::ingest::Recording r;
      (void)deixis::ingest::ReadMsrAction3D(WriteInput("a01_s01_e01_skeleton3D.txt", data, size),
                                            &r);
      break;
    }
    case 9: {
      deixis::sim::Population p;
      (void)deixis::sim::ReadPopulation(WriteInput("in_population.yaml", data, size), &p);
      break;
    }
  }
  return 0;
}
