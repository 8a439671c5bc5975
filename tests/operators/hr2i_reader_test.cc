// The reader of the authors' Kinect v2 CSV recordings: real files read whole and row-aligned,
// malformed ones fail with FILE:LINE.
#include "operators/depth_ingest/datasets.h"
#include "operators/depth_ingest/hr2i_reader.h"
#include "operators/depth_ingest/kinect_v1_readers.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

TEST(Hr2iReader, FaceRowsMustAlignWithSkeletonRows) {
  std::string path = Write("seq.csv", kHeader + Row() + "\n" + Row() + "\n");
  Write("seq_faces.csv", "sep=, \nInInfraredSpace, Bounding Box\n"
                         "1, 0 0 0 0, 0 0, 0 0, 0 0, 0 0, 0 0, 0 0 0 0, 1, 1\n");
  Recording rec;
  Status st = ReadHr2iRecording(path, &rec);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("1 face rows for 2 skeleton rows"), std::string::npos) << st.message();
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
      sum += std::max(f.joint[kinect::kHandLeft].y(), f.joint[kinect::kHandRight].y()) - f.joint[kinect::kHead].y();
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

TEST(KinectV1Readers, AClipThatIsNotWholeFramesIsAClearError) {
  auto p = std::filesystem::temp_directory_path() / "a01_s01_e01_skeleton3D.txt";
  {
    std::ofstream f(p);
    for (int i = 0; i < 19; ++i) f << "0.1 0.2 2.0 1\n";
  }
  Recording rec;
  Status st = ReadMsrAction3D(p.string(), &rec);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("not a whole number of 20-joint frames"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace deixis::ingest
