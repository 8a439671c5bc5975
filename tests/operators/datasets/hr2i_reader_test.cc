// The reader of the authors' Kinect v2 CSV recordings: real files read whole and row-aligned,
// malformed ones fail with FILE:LINE.
#include "operators/datasets/hr2i_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "operators/datasets/datasets.h"
#include "operators/datasets/kinect_v1_readers.h"
#include "tests/operators/data_dir.h"

namespace deixis::ingest {
namespace {

std::string JointField(int j, float x, float y, float z, int state) {
  return std::to_string(j) + " " + std::to_string(x) + " " + std::to_string(y) + " " +
         std::to_string(z) + " " + std::to_string(state);
}

std::string Row(int bad_joint = -1) {
  std::string row = "0, 0, 0, 0, 1, 42, ";
  for (int j = 0; j < 25; ++j) {
    row += (j == bad_joint ? std::string("7 1 2") : JointField(j, 0.1f * j, 1.0f, 2.0f, 2)) + ", ";
  }
  for (int j = 0; j < 25; ++j) row += std::to_string(j) + " 1 0 0 0, ";
  return row;
}

std::string Write(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / "deixis-reader-test";
  std::filesystem::create_directories(dir);
  auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

const std::string kHeader = "sep=, \nLeftHandState, LeftHandTrackingConfidence, Joint0\n";

TEST(Hr2iReader, ReadsAWellFormedFile) {
  std::string path = Write("ok.csv", kHeader + Row() + "\n" + Row() + "\n");
  Recording rec;
  Status st = ReadHr2iRecording(path, &rec);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(rec.frames.size(), 2u);
  EXPECT_EQ(rec.frames[0].body_id, 42u);
  EXPECT_TRUE(rec.frames[0].skeleton.tracked);
  EXPECT_NEAR(rec.frames[1].skeleton.joint[3].x(), 0.3f, 1e-6);
  EXPECT_FALSE(rec.has_faces);
}

TEST(Hr2iReader, AMalformedJointNamesFileAndLine) {
  std::string path = Write("bad.csv", kHeader + Row() + "\n" + Row(5) + "\n");
  Recording rec;
  Status st = ReadHr2iRecording(path, &rec);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message().rfind(path + ":4: Joint5 is `7 1 2`", 0), 0u) << st.message();
}

TEST(Hr2iReader, ATruncatedRowNamesFileAndLine) {
  std::string path = Write("short.csv", kHeader + "0, 0, 0, 0, 1, 42, 0 1 2 3 2\n");
  Recording rec;
  Status st = ReadHr2iRecording(path, &rec);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("short.csv:3: 7 fields"), std::string::npos) << st.message();
}

// "nan", "inf" and 1e30 parse as numbers; a joint there is one the sensor did not see.
TEST(Hr2iReader, NaNAndAbsurdJointsAreNotTracked) {
  std::string row = "0, 0, 0, 0, 1, 42, ";
  for (int j = 0; j < 25; ++j)
    row += (j == 7   ? std::string("7 nan 1 2 2")
            : j == 8 ? std::string("8 1e30 1 2 2")
            : j == 9 ? std::string("9 1 inf 2 2")
                     : JointField(j, 0.1f * j, 1.0f, 2.0f, 2)) +
           ", ";
  for (int j = 0; j < 25; ++j) row += std::to_string(j) + " 1 0 0 0, ";
  Recording rec;
  Status st = ReadHr2iRecording(Write("nan.csv", kHeader + row + "\n"), &rec);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(rec.frames.size(), 1u);
  for (int j : {7, 8, 9})
    EXPECT_EQ(rec.frames[0].skeleton.tracking[j], kinect::Tracking::kNotTracked) << j;
  EXPECT_EQ(rec.frames[0].skeleton.tracking[6], kinect::Tracking::kTracked);
}

TEST(KinectV1Readers, AbsurdJointsAreNotTrackedAndAbsurdFrameNumbersAreErrors) {
  auto p = std::filesystem::temp_directory_path() / "a02_s01_e01_skeleton3D.txt";
  {
    std::ofstream f(p);
    for (int fr = 0; fr < 2; ++fr)
      for (int i = 0; i < 20; ++i)
        f << (i == 12 ? "1e30 0.2 2.0 1\n" : "0.1 0.2 2.0 1\n");  // joint 13: R-hand
  }
  Recording rec;
  ASSERT_TRUE(ReadMsrAction3D(p.string(), &rec).ok());
  ASSERT_FALSE(rec.frames.empty());
  EXPECT_EQ(rec.frames[0].skeleton.tracking[kinect::kHandRight], kinect::Tracking::kNotTracked);
  EXPECT_EQ(rec.frames[0].skeleton.tracking[kinect::kHandLeft], kinect::Tracking::kTracked);
  std::string utk = "1e300";
  for (int i = 0; i < 60; ++i) utk += " 0.5";
  const std::string path = Write("joints_s01_e01.txt", "10" + utk.substr(5) + "\n" + utk + "\n");
  int first = 0;
  Status st = ReadUtKinectJoints(path, &rec, &first);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find(":2: frame number 1e+300 is not a frame number"), std::string::npos)
      << st.message();
}

TEST(Hr2iReader, FaceRowsMustAlignWithSkeletonRows) {
  std::string path = Write("seq.csv", kHeader + Row() + "\n" + Row() + "\n");
  Write("seq_faces.csv",
        "sep=, \nInInfraredSpace, Bounding Box\n"
        "1, 0 0 0 0, 0 0, 0 0, 0 0, 0 0, 0 0, 0 0 0 0, 1, 1\n");
  Recording rec;
  Status st = ReadHr2iRecording(path, &rec);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("1 face rows for 2 skeleton rows"), std::string::npos)
      << st.message();
}

TEST(Hr2iReader, MissingFileIsNotFound) {
  Recording rec;
  EXPECT_EQ(ReadHr2iRecording("/nonexistent.csv", &rec).code(), StatusCode::kNotFound);
}

// Every dev sequence reads whole, faces row-aligned; faces missing in some frames (all-zero rows).
TEST(Hr2iReader, ReadsEveryDevSequenceWithItsFaces) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_hupba");
  size_t frames = 0, no_face = 0;
  for (int n = 10; n < 30; ++n) {
    Recording rec;
    Status st = ReadHr2iRecording(dir + "/HuPBA_seqs" + std::to_string(n) + ".csv", &rec);
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_TRUE(rec.has_faces);
    frames += rec.frames.size();
    for (const auto& f : rec.frames) no_face += !f.face.tracked;
  }
  EXPECT_EQ(frames, 13562u);
  EXPECT_GT(no_face, 0u);
  EXPECT_LT(no_face, frames / 2);
}

// HuPBA's unlabelled stretches are the other activity false alarms are counted on, except in a
// sequence whose labels have a broken row: gt_HuPBA_seqs28's point (`468, 211`) is unknown, and
// the point the joints show at 168-211 counted as a false one.
TEST(Hr2iReader, ASequenceWithARejectedLabelHasNoOtherActivity) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_hupba");
  Dataset ds;
  ASSERT_TRUE(LoadDataset(dir, &ds).ok());
  int with = 0, seen28 = 0;
  for (const auto& s : ds.sequences) {
    if (s.name == "HuPBA_seqs28") {
      ++seen28;
      EXPECT_TRUE(s.unscored[static_cast<int>(Gesture::kPointAt)]);
      EXPECT_TRUE(s.other_activity.empty());
    } else {
      with += !s.other_activity.empty();
    }
  }
  EXPECT_EQ(seen28, 1);
  EXPECT_GE(with, 15) << "the other sequences keep their unlabelled stretches";
}

// The TestSequences' three unnamed users, re-derived from the bodies: each fold's sequences
// agree on the median head-to-lower-foot height within a centimetre and on the hip width within
// two, and any two folds differ by more than that in one of them.
TEST(Hr2iReader, TestSequencesAreGroupedByTheirUsersBodies) {
  DEIXIS_REQUIRE_DATA(extras, "hr2i_extras");
  Dataset ds;
  ASSERT_TRUE(LoadDataset(extras + "/TestSequence", &ds).ok());
  ASSERT_EQ(ds.sequences.size(), 7u);
  auto median = [](std::vector<float> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  struct Body {
    std::string fold;
    float height, hips;
  };
  std::vector<Body> bodies;
  for (const auto& s : ds.sequences) {
    std::vector<float> height, hips;
    for (const auto& f : s.recording.frames) {
      const kinect::Skeleton& k = f.skeleton;
      using kinect::Tracking;
      if (k.Usable(kinect::kHead, Tracking::kTracked) &&
          k.Usable(kinect::kFootLeft, Tracking::kTracked) &&
          k.Usable(kinect::kFootRight, Tracking::kTracked))
        height.push_back(k.joint[kinect::kHead].y() -
                         std::min(k.joint[kinect::kFootLeft].y(), k.joint[kinect::kFootRight].y()));
      if (k.Usable(kinect::kHipLeft, Tracking::kTracked) &&
          k.Usable(kinect::kHipRight, Tracking::kTracked))
        hips.push_back((k.joint[kinect::kHipLeft] - k.joint[kinect::kHipRight]).norm());
    }
    ASSERT_GT(height.size(), 300u) << s.name;
    ASSERT_GT(hips.size(), 300u) << s.name;
    bodies.push_back({s.fold, median(height), median(hips)});
    EXPECT_EQ(s.subject, "hr2i_test/" + s.name) << "still scored one sequence at a time";
  }
  std::set<std::string> folds;
  for (const Body& b : bodies) folds.insert(b.fold);
  EXPECT_EQ(folds.size(), 3u) << "three users";
  for (size_t i = 0; i < bodies.size(); ++i)
    for (size_t j = i + 1; j < bodies.size(); ++j) {
      const float dh = std::fabs(bodies[i].height - bodies[j].height),
                  dw = std::fabs(bodies[i].hips - bodies[j].hips);
      if (bodies[i].fold == bodies[j].fold) {
        EXPECT_LT(dh, 0.01f) << ds.sequences[i].name << " " << ds.sequences[j].name;
        EXPECT_LT(dw, 0.02f) << ds.sequences[i].name << " " << ds.sequences[j].name;
      } else {
        EXPECT_TRUE(dh > 0.02f || dw > 0.04f)
            << ds.sequences[i].name << " " << ds.sequences[j].name << ": " << dh << " " << dw;
      }
    }
}

}  // namespace
}  // namespace deixis::ingest

namespace deixis::ingest {
namespace {

// UTKinect: 20-joint rows at 7-15 Hz become a 30 Hz stream; each episode has its wave label.
TEST(KinectV1Readers, UtKinectEpisodesBecomeThirtyHertzStreamsWithTheirWave) {
  DEIXIS_REQUIRE_DATA(dir, "utkinect_action3d");
  Dataset ds;
  Status st = LoadDataset(dir, &ds);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(ds.sequences.size(), 14u);
  double mean_sum = 0;
  for (const auto& s : ds.sequences) {
    ASSERT_EQ(s.labels.size(), 1u) << s.name;
    EXPECT_EQ(s.labels[0].gesture, Gesture::kWave);
    EXPECT_LT(s.labels[0].begin, s.labels[0].end);
    EXPECT_TRUE(s.unscored[1] && s.unscored[2] && s.unscored[3]);
    // During the wave the higher hand is on average near head height (PROVENANCE: −0.02 m).
    double sum = 0;
    for (int i = s.labels[0].begin; i <= s.labels[0].end; ++i) {
      const auto& f = s.recording.frames[i].skeleton;
      sum += std::max(f.joint[kinect::kHandLeft].y(), f.joint[kinect::kHandRight].y()) -
             f.joint[kinect::kHead].y();
    }
    mean_sum += sum / (s.labels[0].end - s.labels[0].begin + 1);
  }
  EXPECT_NEAR(mean_sum / ds.sequences.size(), -0.02, 0.1);
  Recording rec;
  int first = 0;
  ASSERT_TRUE(ReadUtKinectJoints(dir + "/joints_s04_e01.txt", &rec, &first).ok());
  EXPECT_EQ(first, 300);  // the first row's frame number
}

// MSR Action3D: 15 fps clips become 30 Hz; a01, a02 and a11 are waves.
TEST(KinectV1Readers, MsrClipsAreLabelledByTheirActionNumber) {
  DEIXIS_REQUIRE_DATA(dir, "msr_action3d");
  Dataset ds;
  Status st = LoadDataset(dir, &ds);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(ds.sequences.size(), 412u);
  int waves = 0;
  for (const auto& s : ds.sequences) {
    EXPECT_TRUE(s.clip);
    waves += !s.labels.empty();
  }
  EXPECT_EQ(waves, 63);  // 21 each of a01, a02, a11 (PROVENANCE)
}

// A known frame of each Kinect v1 layout: every joint lands on its Kinect v2 joint, and each row
// at its time on the 30 Hz stream (UTKinect: its frame number less the first one; MSR Action3D:
// twice its index at 15 fps), the frames between rows interpolated. The expected values are read
// from the file here, independently of the reader.
std::vector<std::vector<double>> Numbers(const std::string& path, size_t max_lines) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path);
  std::string line;
  while (rows.size() < max_lines && std::getline(in, line)) {
    std::istringstream ss(line);
    std::vector<double> v;
    double x;
    while (ss >> x) v.push_back(x);
    if (!v.empty()) rows.push_back(v);
  }
  return rows;
}

TEST(KinectV1Readers, UtKinectJointsAndFrameTimesOfAKnownRow) {
  DEIXIS_REQUIRE_DATA(dir, "utkinect_action3d");
  // A repeated frame number (3.4 % of rows, PROVENANCE; the file's first two) keeps its last row.
  std::vector<std::vector<double>> rows;
  for (auto& r : Numbers(dir + "/joints_s04_e01.txt", 20)) {
    ASSERT_EQ(r.size(), 61u);
    if (!rows.empty() && rows.back()[0] == r[0])
      rows.back() = r;
    else
      rows.push_back(r);
  }
  ASSERT_GE(rows.size(), 2u);
  Recording rec;
  int first = 0;
  ASSERT_TRUE(ReadUtKinectJoints(dir + "/joints_s04_e01.txt", &rec, &first).ok());
  ASSERT_EQ(first, static_cast<int>(rows[0][0]));
  // Kinect v1 SDK order (PROVENANCE) -> the v2 joints the features use.
  const int v2[20] = {
      kinect::kSpineBase,     kinect::kSpineMid,   kinect::kNeck,       kinect::kHead,
      kinect::kShoulderLeft,  kinect::kElbowLeft,  kinect::kWristLeft,  kinect::kHandLeft,
      kinect::kShoulderRight, kinect::kElbowRight, kinect::kWristRight, kinect::kHandRight,
      kinect::kHipLeft,       kinect::kKneeLeft,   kinect::kAnkleLeft,  kinect::kFootLeft,
      kinect::kHipRight,      kinect::kKneeRight,  kinect::kAnkleRight, kinect::kFootRight};
  const int step = static_cast<int>(rows[1][0] - rows[0][0]);
  ASSERT_GT(step, 1);  // frame numbers step by 2-6: the rows are 7-15 Hz on the 30 Hz index
  for (int r = 0; r < 2; ++r) {
    const int at = static_cast<int>(rows[r][0]) - first;
    ASSERT_LT(at, static_cast<int>(rec.frames.size()));
    for (int k = 0; k < 20; ++k)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(rec.frames[at].skeleton.joint[v2[k]][c], rows[r][1 + 3 * k + c], 1e-5)
            << "row " << r << " joint " << k;
  }
  // Halfway between the two rows: the mean of the two.
  if (step % 2 == 0) {
    const float mid = 0.5f * static_cast<float>(rows[0][1 + 3 * 11 + 1] + rows[1][1 + 3 * 11 + 1]);
    EXPECT_NEAR(rec.frames[step / 2].skeleton.joint[kinect::kHandRight].y(), mid, 1e-5);
  }
}

TEST(KinectV1Readers, MsrJointsAndFrameTimesOfAKnownFrame) {
  DEIXIS_REQUIRE_DATA(dir, "msr_action3d");
  const std::string path = dir + "/a01_s02_e01_skeleton3D.txt";
  const auto rows = Numbers(path, 40);  // two frames of 20 joints
  ASSERT_EQ(rows.size(), 40u);
  Recording rec;
  ASSERT_TRUE(ReadMsrAction3D(path, &rec).ok());
  // MSR order (PROVENANCE) -> v2.
  const int v2[20] = {
      kinect::kShoulderLeft, kinect::kShoulderRight, kinect::kNeck,       kinect::kSpineMid,
      kinect::kHipLeft,      kinect::kHipRight,      kinect::kSpineBase,  kinect::kElbowLeft,
      kinect::kElbowRight,   kinect::kWristLeft,     kinect::kWristRight, kinect::kHandLeft,
      kinect::kHandRight,    kinect::kKneeLeft,      kinect::kKneeRight,  kinect::kAnkleLeft,
      kinect::kAnkleRight,   kinect::kFootLeft,      kinect::kFootRight,  kinect::kHead};
  for (int f = 0; f < 2; ++f)
    for (int k = 0; k < 20; ++k)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(rec.frames[2 * f].skeleton.joint[v2[k]][c], rows[20 * f + k][c], 1e-5)
            << "frame " << f << " joint " << k;
  // 15 fps: frame 1 of the clip is 1/15 s in, index 2 at 30 Hz; index 1 is halfway.
  EXPECT_NEAR(rec.frames[1].skeleton.joint[kinect::kHead].x(), 0.5 * (rows[19][0] + rows[39][0]),
              1e-5);
  // The clip's length: twice its frames less one.
  const size_t lines = Numbers(path, 1u << 20).size();
  EXPECT_EQ(rec.frames.size(), 2 * (lines / 20) - 1);
}

TEST(KinectV1Readers, AClipThatIsNotWholeFramesIsAClearError) {
  auto p = std::filesystem::temp_directory_path() / "a01_s01_e01_skeleton3D.txt";
  {
    std::ofstream f(p);
    for (int i = 0; i < 19; ++i) f << "0.1 0.2 2.0 1\n";
  }
  Recording rec;
  Status st = ReadMsrAction3D(p.string(), &rec);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("not a whole number of 20-joint frames"), std::string::npos)
      << st.message();
}

}  // namespace
}  // namespace deixis::ingest
