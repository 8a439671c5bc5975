// The reader of the authors' Kinect v2 CSV recordings: real files read whole and row-aligned,
// malformed ones fail with FILE:LINE.
#include "operators/depth_ingest/hr2i_reader.h"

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
