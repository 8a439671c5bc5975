// Messages read from a file or another process are verified before anything reads them.
#include "graph/message.h"

#include <gtest/gtest.h>

namespace deixis::graph {
namespace {

std::vector<uint8_t> BuildBody() {
  flatbuffers::FlatBufferBuilder fbb;
  auto hdr = msg::CreateHeader(fbb, 3, 100, 90);
  std::vector<msg::Joint> joints(25, msg::Joint(0.1f, 0.2f, 2.0f, msg::TrackingState::Tracked));
  auto jv = fbb.CreateVectorOfStructs(joints);
  msg::BodyFrameBuilder b(fbb);
  b.add_header(hdr);
  b.add_joints(jv);
  b.add_tracked(true);
  fbb.Finish(b.Finish());
  return {fbb.GetBufferPointer(), fbb.GetBufferPointer() + fbb.GetSize()};
}

TEST(Messages, AWellFormedBufferVerifiesAndKeepsItsHeader) {
  MessagePtr m;
  ASSERT_TRUE(MessageFromBytes("BodyFrame", BuildBody(), &m).ok());
  EXPECT_EQ(m->type(), "BodyFrame");
  EXPECT_EQ(m->header()->seq(), 3u);
  EXPECT_EQ(m->header()->origin_ns(), 90);
  ASSERT_NE(m->As<msg::BodyFrame>(), nullptr);
  EXPECT_EQ(m->As<msg::BodyFrame>()->joints()->size(), 25u);
  EXPECT_EQ(m->As<msg::DepthFrame>(), nullptr);  // typed access checks the type
}

TEST(Messages, ATruncatedBufferIsRefusedWithAClearError) {
  std::vector<uint8_t> bytes = BuildBody();
  bytes.resize(bytes.size() / 2);
  MessagePtr m;
  Status st = MessageFromBytes("BodyFrame", bytes, &m);
  EXPECT_EQ(st.code(), StatusCode::kDataLoss);
  EXPECT_NE(st.message().find("do not verify as a BodyFrame"), std::string::npos) << st.message();
  EXPECT_EQ(m, nullptr);
}

TEST(Messages, GarbageIsRefused) {
  std::vector<uint8_t> bytes(300);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(i * 37 + 11);
  MessagePtr m;
  EXPECT_FALSE(MessageFromBytes("DepthFrame", bytes, &m).ok());
  EXPECT_FALSE(MessageFromBytes("NoSuchType", BuildBody(), &m).ok());
}

TEST(Messages, EveryTypeIsKnownByName) {
  size_t n = 0;
  const msg::MessageTypeInfo* all = msg::AllMessageTypes(&n);
  EXPECT_EQ(n, 16u);
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(msg::FindMessageType(all[i].name), &all[i]);
}

}  // namespace
}  // namespace deixis::graph
