// The MCAP writer and reader (graph/mcap.h): what is written is read back; a file cut off
// mid-write is read up to its last whole chunk; a corrupt one fails naming the offset. The
// independent check is @mcap/core's reader (tests/capture/mcap_core_check.mjs, in ctest).
#include "graph/mcap.h"

#include <flatbuffers/reflection.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#if defined(__SANITIZE_ADDRESS__)
#define DEIXIS_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DEIXIS_ASAN 1
#endif
#endif
#ifdef DEIXIS_ASAN
#include <sanitizer/lsan_interface.h>
#endif

#include "graph/message_text.h"
#include "messages/schemas.h"

namespace deixis::mcap {
namespace {

// A message index of length 0 early in the data section made the following bytes read as records;
// one of them ended the data, and the capture was "complete" with 63 of its 1,020 messages (and
// replayed "identical"). The summary's counts now catch it.
TEST(Mcap, ADamagedRecordThatCutsTheReadingShortIsCaughtByTheSummary) {
  std::ifstream in(std::string(DEIXIS_SOURCE_DIR) + "/tests/replay/sim_short.mcap",
                   std::ios::binary);
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(b.size(), 1000u);
  size_t p = 8;
  bool patched = false;
  while (p + 9 <= b.size()) {
    uint64_t len = 0;
    std::memcpy(&len, b.data() + p + 1, 8);
    if (b[p] == 0x07) {  // the first message index
      const uint64_t zero = 0;
      std::memcpy(b.data() + p + 1, &zero, 8);
      patched = true;
      break;
    }
    p += 9 + len;
  }
  ASSERT_TRUE(patched);
  const std::string path =
      (std::filesystem::temp_directory_path() / "deixis-bad-index.mcap").string();
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  std::unique_ptr<Reader> r;
  ASSERT_TRUE(
      Reader::Open(std::string(DEIXIS_SOURCE_DIR) + "/tests/replay/sim_short.mcap", &r).ok());
  const size_t messages = r->messages().size();
  const uint64_t chunks = r->chunks();
  const Status st = Reader::Open(path, &r);
  ASSERT_FALSE(st.ok());
  // The whole capture's counts, as the intact file gives them; the damaged one stops early.
  EXPECT_NE(
      st.message().find(fmt::format(
          "the summary counts {} messages in {} chunks, the data section gave ", messages, chunks)),
      std::string::npos)
      << st.message();
  EXPECT_NE(st.message().find("a damaged record cut the reading short"), std::string::npos)
      << st.message();
}

// A capture's schema whose field points past the schema's tables: flatbuffers' verifier passed
// it and the reflection walk of `inspect` then tripped an assertion. It is refused, named.
TEST(Schemas, AnOutOfRangeTypeIndexIsRefusedBeforeAnyWalk) {
  const uint8_t* bfbs = nullptr;
  size_t size = 0;
  ASSERT_TRUE(msg::BinarySchema("BodyFrame", &bfbs, &size));
  std::string why;
  ASSERT_TRUE(graph::SchemaIsSound(bfbs, size, &why)) << why;
  std::vector<uint8_t> bad(bfbs, bfbs + size);
  const reflection::Schema* s = reflection::GetSchema(bfbs);
  size_t at = 0;
  for (const reflection::Object* o : *s->objects())
    for (const reflection::Field* f : *o->fields())
      if (at == 0 && f->type()->base_type() == reflection::Obj)
        if (const uint8_t* p = reinterpret_cast<const flatbuffers::Table*>(f->type())->GetAddressOf(
                reflection::Type::VT_INDEX))
          at = static_cast<size_t>(p - bfbs);
  ASSERT_NE(at, 0u) << "a field of a table type";
  const int32_t huge = 9999;
  std::memcpy(bad.data() + at, &huge, sizeof huge);
  flatbuffers::Verifier v(bad.data(), bad.size());
  EXPECT_TRUE(reflection::VerifySchemaBuffer(v)) << "the buffer itself still verifies";
  EXPECT_FALSE(graph::SchemaIsSound(bad.data(), bad.size(), &why));
  EXPECT_NE(why.find("table or struct index 9999"), std::string::npos) << why;
  EXPECT_FALSE(graph::SchemaIsSound(bad.data(), 16, &why));  // cut short
}

// A field whose base type is no flatbuffers type (43; the fuzzer's find): merely loading it as a
// reflection::BaseType is undefined, and every walk switches on it. Refused, named.
TEST(Schemas, ABaseTypeOutsideFlatbuffersTypesIsRefused) {
  const uint8_t* bfbs = nullptr;
  size_t size = 0;
  ASSERT_TRUE(msg::BinarySchema("BodyFrame", &bfbs, &size));
  std::vector<uint8_t> bad(bfbs, bfbs + size);
  const reflection::Schema* s = reflection::GetSchema(bfbs);
  size_t at = 0;
  for (const reflection::Object* o : *s->objects())
    for (const reflection::Field* f : *o->fields())
      if (at == 0)
        if (const uint8_t* p = reinterpret_cast<const flatbuffers::Table*>(f->type())->GetAddressOf(
                reflection::Type::VT_BASE_TYPE))
          at = static_cast<size_t>(p - bfbs);
  ASSERT_NE(at, 0u) << "a field with a stored base type";
  bad[at] = 43;
  std::string why;
  EXPECT_FALSE(graph::SchemaIsSound(bad.data(), bad.size(), &why));
  EXPECT_NE(why.find("base type 43"), std::string::npos) << why;
}

std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / "deixis-tests";
  std::filesystem::create_directories(dir);
  return (dir / (std::to_string(::getpid()) + "-" + name)).string();
}

// A writer left open on purpose is not a leak to report (LeakSanitizer, the sanitizer leg).
void IgnoreLeak(const void* p) {
#ifdef DEIXIS_ASAN
  __lsan_ignore_object(p);
#else
  (void)p;
#endif
}

// 300 messages on two channels, 10 ms apart, in chunks of at most 4 KiB.
std::string WriteSample(const std::string& name, bool close = true) {
  const std::string path = TempPath(name);
  std::unique_ptr<Writer> w;
  EXPECT_TRUE(Writer::Open(path, "deixis-test", &w, 4096).ok());
  const uint16_t s = w->AddSchema("deixis.msg.BodyFrame", "flatbuffer", {1, 2, 3});
  const uint16_t a = w->AddChannel(s, "body", "flatbuffer", {{"type", "BodyFrame"}});
  const uint16_t b = w->AddChannel(s, "other", "flatbuffer");
  for (uint32_t i = 0; i < 300; ++i) {
    std::vector<uint8_t> data(50 + i % 7, static_cast<uint8_t>(i));
    EXPECT_TRUE(w->Write(i % 3 == 0 ? b : a, i, 1'000'000'000ull + i * 10'000'000ull, i,
                         data.data(), data.size())
                    .ok());
  }
  if (close)
    EXPECT_TRUE(w->Close().ok());
  else
    IgnoreLeak(w.release());  // never closed: as if the power went (its chunks were flushed)
  return path;
}

TEST(Mcap, WhatIsWrittenIsReadBackInTimeOrderWithItsChannelsAndSchemas) {
  const std::string path = WriteSample("sample.mcap");
  std::unique_ptr<Reader> r;
  Status st = Reader::Open(path, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_FALSE(r->truncated());
  ASSERT_EQ(r->messages().size(), 300u);
  ASSERT_EQ(r->channels().size(), 2u);
  EXPECT_EQ(r->channels()[0].metadata.at("type"), "BodyFrame");
  ASSERT_NE(r->FindSchema(r->channels()[0].schema_id), nullptr);
  EXPECT_EQ(r->FindSchema(r->channels()[0].schema_id)->data, (std::vector<uint8_t>{1, 2, 3}));
  EXPECT_GT(r->chunks(), 5u);
  for (uint32_t i = 0; i < 300; ++i) {
    EXPECT_EQ(r->messages()[i].sequence, i);
    EXPECT_EQ(r->messages()[i].data.size(), 50u + i % 7);
  }
  std::vector<Message> range;
  ASSERT_TRUE(r->ReadRange(2'000'000'000ull, 2'100'000'000ull, &range).ok());
  ASSERT_EQ(range.size(), 10u);  // 2.00 s ... 2.09 s
  EXPECT_EQ(range.front().sequence, 100u);
}

// A capture that cannot be created is an error at Open, and nothing is written on destruction
// (the destructor wrote to the null file handle: SIGSEGV).
TEST(Mcap, ACaptureThatCannotBeCreatedIsAnErrorAndNoCrash) {
  for (const std::string& path : {std::string("/nonexistent-folder/c.mcap"),
                                  std::filesystem::temp_directory_path().string()}) {
    std::unique_ptr<Writer> w;
    Status st = Writer::Open(path, "deixis-test", &w);
    EXPECT_FALSE(st.ok()) << path;
    EXPECT_NE(st.message().find("cannot create the capture"), std::string::npos) << st.message();
  }
}

TEST(Mcap, ACaptureCutOffMidWriteIsReadUpToItsLastWholeChunk) {
  const std::string path = WriteSample("cut.mcap");
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size * 6 / 10);  // somewhere inside a chunk
  std::unique_ptr<Reader> r;
  Status st = Reader::Open(path, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_TRUE(r->truncated());
  EXPECT_NE(r->note().find("cut off"), std::string::npos) << r->note();
  EXPECT_GT(r->messages().size(), 100u);
  EXPECT_LT(r->messages().size(), 300u);
  for (size_t i = 0; i < r->messages().size(); ++i)
    EXPECT_EQ(r->messages()[i].sequence, i);  // a prefix

  const std::string never = WriteSample("never_closed.mcap", false);
  ASSERT_TRUE(Reader::Open(never, &r).ok());
  EXPECT_TRUE(r->truncated());
  EXPECT_GT(r->messages().size(), 250u);  // all but the last, open chunk
}

TEST(Mcap, ACorruptCaptureFailsNamingTheOffset) {
  const std::string path = WriteSample("corrupt.mcap");
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(900);
  f.put('\x5a');
  f.close();
  std::unique_ptr<Reader> r;
  Status st = Reader::Open(path, &r);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("offset"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("corrupt"), std::string::npos) << st.message();
  std::ofstream(TempPath("notmcap.mcap")) << "hello";
  st = Reader::Open(TempPath("notmcap.mcap"), &r);
  EXPECT_NE(st.message().find("offset 0: not an MCAP file"), std::string::npos) << st.message();
}

TEST(Mcap, EveryMessageTypeHasItsBinarySchema) {
  const uint8_t* data = nullptr;
  size_t size = 0;
  ASSERT_TRUE(msg::BinarySchema("BodyFrame", &data, &size));
  EXPECT_GT(size, 200u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(data) + 4, 4),
            "BFBS");  // reflection's file identifier
  EXPECT_FALSE(msg::BinarySchema("NoSuchType", &data, &size));
}

}  // namespace
}  // namespace deixis::mcap
