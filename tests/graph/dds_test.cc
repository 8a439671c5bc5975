// The DDS transport (graph/dds_transport.h), with a second process (dds_peer) on this host: the
// network path carries the bytes as they were; with RouDi running, the message is built in a loaned
// shared-memory chunk and read in place, without a copy on either side (proved by address: the
// same /dev/shm segment and offset in both processes); without RouDi, shared memory falls back to
// the network path with a warning, at once; oversized messages are refused with the sizes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "graph/dds_transport.h"
#include "tests/graph/shm_maps.h"

extern char** environ;

namespace deixis::graph::dds {
namespace {

struct Got {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::vector<uint8_t>> messages;
  std::vector<std::pair<std::string, size_t>> where;  // shm segment and offset ("" when not in shm)
  void Add(const uint8_t* d, size_t n) {
    std::lock_guard<std::mutex> lk(mu);
    messages.emplace_back(d, d + n);
    std::string seg;
    size_t off = 0;
    where.push_back(testing::ShmOffset(d, &seg, &off) ? std::make_pair(seg, off)
                                                      : std::make_pair(std::string(), size_t{0}));
    cv.notify_all();
  }
  bool WaitFor(size_t n, int seconds) {
    std::unique_lock<std::mutex> lk(mu);
    return cv.wait_for(lk, std::chrono::seconds(seconds), [&] { return messages.size() >= n; });
  }
};

// Starts dds_peer (or `binary`) with its stdout into `out`.
pid_t StartPeer(const std::vector<std::string>& args, const std::string& out,
                const char* binary = DEIXIS_DDS_PEER) {
  std::vector<std::string> a = {binary};
  a.insert(a.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}
std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// Runs dds_peer to its end; returns its stdout.
std::string RunPeer(const std::vector<std::string>& args) {
  const std::string out =
      (std::filesystem::temp_directory_path() / ("dds_peer_" + std::to_string(::getpid()) + ".txt"))
          .string();
  const pid_t pid = StartPeer(args, out);
  int status = 0;
  waitpid(pid, &status, 0);
  return Slurp(out);
}

// A participant on the network path only, in `domain`.
Status NetworkParticipant(uint32_t domain, std::unique_ptr<Participant>* p) {
  Options o;
  o.domain = domain;
  o.shared_memory = false;
  return Participant::Create(o, p, nullptr);
}

// What a reader accepts of a received envelope {offset, size, data}: the message within its data,
// and starting 4-aligned (flatbuffers reads tables in place: offset 1, the fuzzer's find, made the
// verifier itself read misaligned); anything else is dropped.
TEST(Envelope, OnlyAMessageWithinItsDataAndAlignedIsRead) {
  alignas(8) uint8_t env[8 + 64] = {};
  auto set = [&](uint32_t offset, uint32_t size) {
    std::memcpy(env, &offset, 4);
    std::memcpy(env + 4, &size, 4);
  };
  const uint8_t* data = nullptr;
  size_t size = 0;
  set(16, 48);
  ASSERT_TRUE(EnvelopeMessage(env, sizeof env, &data, &size));
  EXPECT_EQ(data, env + 8 + 16);
  EXPECT_EQ(size, 48u);
  set(16, 49);  // one past the data
  EXPECT_FALSE(EnvelopeMessage(env, sizeof env, &data, &size));
  set(0xfffffff0u, 0x20);  // offset + size wraps 32 bits
  EXPECT_FALSE(EnvelopeMessage(env, sizeof env, &data, &size));
  set(0, 0);  // no message
  EXPECT_FALSE(EnvelopeMessage(env, sizeof env, &data, &size));
  for (uint32_t off : {1u, 2u, 3u, 5u}) {
    set(off, 8);
    EXPECT_FALSE(EnvelopeMessage(env, sizeof env, &data, &size)) << "offset " << off;
  }
  EXPECT_FALSE(EnvelopeMessage(env, 7, &data, &size));  // not even a header
}

TEST(Dds, TheNetworkPathCarriesTheBytesBetweenProcesses) {
  std::unique_ptr<Participant> p;
  ASSERT_TRUE(NetworkParticipant(41, &p).ok());
  EXPECT_FALSE(p->shared_memory());
  Got got;
  std::unique_ptr<Reader> r;
  ASSERT_TRUE(p->CreateReader(
                   "net_test", 1000, [&](dds::Received m) { got.Add(m.data, m.size); }, &r)
                  .ok());
  const std::string peer = RunPeer({"write", "41", "net_test", "1000", "5", "net"});
  ASSERT_TRUE(got.WaitFor(5, 10)) << peer;
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(got.messages[i].size(), 1000u);
    for (size_t k = 0; k < 1000; ++k) ASSERT_EQ(got.messages[i][k], static_cast<uint8_t>(i + k));
  }
}

// Between hosts only the bytes used go on the wire: a 64-byte message in the variable-size
// envelope is 72 bytes of CDR (its 4-byte header, the length, the bytes), where the fixed-size
// envelope of its 4 KiB class serializes the whole array (4,108 bytes).
TEST(Dds, BetweenHostsOnlyTheMessagesBytesGoOnTheWire) {
  std::unique_ptr<Participant> p;
  ASSERT_TRUE(NetworkParticipant(45, &p).ok());
  std::mutex mu;
  std::vector<size_t> fixed_wire, var_wire;
  Got got;
  std::unique_ptr<Reader> fixed, var;
  ASSERT_TRUE(p->CreateReader(
                   "wire_fixed", 64,
                   [&](dds::Received m) {
                     std::lock_guard<std::mutex> lk(mu);
                     fixed_wire.push_back(m.wire_bytes);
                   },
                   &fixed)
                  .ok());
  ASSERT_TRUE(p->CreateReader(
                   "wire_var", 64,
                   [&](dds::Received m) {
                     {
                       std::lock_guard<std::mutex> lk(mu);
                       var_wire.push_back(m.wire_bytes);
                     }
                     got.Add(m.data, m.size);
                   },
                   &var, nullptr, {}, false, true)
                  .ok());
  const std::string a = RunPeer({"write", "45", "wire_fixed", "64", "3", "net"});
  const std::string b = RunPeer({"write", "45", "wire_var", "64", "3", "var"});
  ASSERT_TRUE(got.WaitFor(3, 10)) << b;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(got.messages[i].size(), 64u);
    for (size_t k = 0; k < 64; ++k)
      ASSERT_EQ(got.messages[i][k], static_cast<uint8_t>(i + k)) << "message " << i;
  }
  std::lock_guard<std::mutex> lk(mu);
  ASSERT_FALSE(fixed_wire.empty()) << a;
  for (size_t n : var_wire) EXPECT_EQ(n, 72u);
  for (size_t n : fixed_wire) EXPECT_GE(n, 4096u + 8);
}

// A variable-size envelope is read only when its CDR is whole and its length within bounds.
TEST(Envelope, AVariableEnvelopeIsReadOnlyWithinItsBytes) {
  uint8_t cdr[16] = {0x00, 0x01, 0, 0, 4, 0, 0, 0, 'a', 'b', 'c', 'd', 0, 0, 0, 0};
  const uint8_t* data = nullptr;
  size_t size = 0;
  ASSERT_TRUE(VariableEnvelopeMessage(cdr, 12, 4096, &data, &size));
  EXPECT_EQ(size, 4u);
  EXPECT_EQ(data, cdr + 8);
  EXPECT_FALSE(VariableEnvelopeMessage(cdr, 11, 4096, &data, &size));  // cut short
  EXPECT_FALSE(VariableEnvelopeMessage(cdr, 12, 3, &data, &size));     // above the topic's size
  EXPECT_FALSE(VariableEnvelopeMessage(cdr, 7, 4096, &data, &size));   // no length
  cdr[1] = 0x00;                                                       // big endian
  EXPECT_FALSE(VariableEnvelopeMessage(cdr, 12, 4096, &data, &size));
  cdr[1] = 0x01;
  cdr[4] = 0;  // empty
  EXPECT_FALSE(VariableEnvelopeMessage(cdr, 12, 4096, &data, &size));
}

TEST(Dds, OversizedMessagesAreRefusedWithTheirSizes) {
  std::unique_ptr<Participant> p;
  ASSERT_TRUE(NetworkParticipant(42, &p).ok());
  std::unique_ptr<Writer> w;
  Status st = p->CreateWriter("big", 3 << 20, &w);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("exceed the largest envelope (2097152 bytes)"), std::string::npos)
      << st.message();
  ASSERT_TRUE(p->CreateWriter("small", 100, &w).ok());
  std::vector<uint8_t> msg(5000, 1);
  st = w->Write(msg.data(), msg.size());
  EXPECT_NE(st.message().find("a 5000 byte message does not fit its 4096 byte envelope"),
            std::string::npos)
      << st.message();
}

// Within one host shared memory is guarded by file permissions: the RouDi configuration deploy
// writes gives the payload segment to one group (the deploying user's), and takes no name that
// could be anything but a group's.
TEST(Dds, TheRouDiConfigurationGivesThePayloadSegmentToOneGroup) {
  const std::string toml = RouDiConfig({4096}, 8, "robot-ops");
  EXPECT_NE(toml.find("[[segment]]\nreader = \"robot-ops\"\nwriter = \"robot-ops\"\n"),
            std::string::npos)
      << toml;
  EXPECT_NE(toml.find("[[segment.mempool]]"), std::string::npos);
  EXPECT_EQ(RouDiConfig({4096}, 8).find("reader"), std::string::npos);  // RouDi's own group
  EXPECT_EQ(RouDiConfig({4096}, 8, "x\"\nwriter = \"other"), "");
  EXPECT_EQ(RouDiConfig({4096}, 8, "a b"), "");
  EXPECT_FALSE(OwnGroup().empty());
}

TEST(Dds, WithoutRouDiSharedMemoryFallsBackToTheNetworkAtOnce) {
  if (RouDiRunning()) GTEST_SKIP() << "a RouDi runs on this host";
  Options o;
  o.domain = 43;
  o.shared_memory = true;
  std::unique_ptr<Participant> p;
  std::string warning;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(Participant::Create(o, &p, &warning).ok());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));  // not the 60 s block
  EXPECT_FALSE(p->shared_memory());
  EXPECT_NE(warning.find("RouDi is not running"), std::string::npos);
}

class RouDi {
 public:
  explicit RouDi(std::vector<size_t> classes = {4096, 65536, 524288}) {
    std::ofstream(cfg) << RouDiConfig(classes, 64);
    std::vector<std::string> a = {"iox-roudi", "-c", cfg, "-l", "warning"};
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    if (posix_spawnp(&pid_, "iox-roudi", nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
    for (int i = 0; i < 50 && pid_ > 0 && !RouDiRunning(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ~RouDi() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      for (int i = 0; i < 50 && waitpid(pid_, &status, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (waitpid(pid_, &status, WNOHANG) == 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
      }
    }
  }
  bool up() const { return pid_ > 0 && RouDiRunning(); }
  const std::string cfg =
      (std::filesystem::temp_directory_path() / "deixis-test-roudi.toml").string();

 private:
  pid_t pid_ = -1;
};

// A RouDi without a pool for the topic's envelope (one deixis did not start, with its own pools):
// a loan would abort the process, so the topic goes over the network path, with a warning that
// names the topic and the sizes; the messages still arrive.
TEST(Dds, ATopicLargerThanEveryPoolOfTheRunningRouDiGoesOverTheNetwork) {
  if (RouDiRunning()) GTEST_SKIP() << "another RouDi runs on this host: this test starts its own";
  RouDi roudi({4096, 65536});
  if (!roudi.up()) GTEST_SKIP() << "iox-roudi could not be started (apt-get install iceoryx)";
  const auto dir = std::filesystem::temp_directory_path();
  const std::string rout =
      (dir / ("dds_big_reader_" + std::to_string(::getpid()) + ".txt")).string();
  const std::string wout =
      (dir / ("dds_big_writer_" + std::to_string(::getpid()) + ".txt")).string();
  const pid_t reader = StartPeer({"read", "48", "big_test", "300000", "3", "shm", roudi.cfg}, rout);
  for (int i = 0; i < 50 && Slurp(rout).find("ready") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const pid_t writer =
      StartPeer({"write", "48", "big_test", "300000", "3", "shm", roudi.cfg}, wout);
  int status = 0;
  waitpid(writer, &status, 0);
  waitpid(reader, &status, 0);
  const std::string r = Slurp(rout), w = Slurp(wout);
  EXPECT_NE(w.find("warning topic big_test: a loan of its 524296 byte envelope needs a 524400 byte "
                   "chunk, but the largest "
                   "memory pool of the running RouDi (" +
                   roudi.cfg + ") holds 65664 bytes: over the network path instead"),
            std::string::npos)
      << w;
  EXPECT_NE(w.find("writer network"), std::string::npos) << w;
  for (int i = 0; i < 3; ++i)
    EXPECT_NE(r.find("message " + std::to_string(i) + " at heap intact"), std::string::npos) << r;
}

// Both ends are child processes: RouDi, when it stops, terminates the processes still registered
// with it, and iceoryx's registration lasts as long as the process.
TEST(Dds, SharedMemoryCarriesAMessageWithoutACopyOnEitherSide) {
  if (RouDiRunning()) GTEST_SKIP() << "another RouDi runs on this host: this test starts its own";
  RouDi roudi;
  if (!roudi.up()) GTEST_SKIP() << "iox-roudi could not be started (apt-get install iceoryx)";
  const auto dir = std::filesystem::temp_directory_path();
  const std::string rout = (dir / ("dds_reader_" + std::to_string(::getpid()) + ".txt")).string();
  const std::string wout = (dir / ("dds_writer_" + std::to_string(::getpid()) + ".txt")).string();
  const pid_t reader = StartPeer({"read", "44", "shm_test", "60000", "3", "shm"}, rout);
  for (int i = 0; i < 50 && Slurp(rout).find("ready") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const pid_t writer = StartPeer({"write", "44", "shm_test", "60000", "3", "shm"}, wout);
  int status = 0;
  waitpid(writer, &status, 0);
  waitpid(reader, &status, 0);
  const std::string r = Slurp(rout), w = Slurp(wout);
  EXPECT_NE(r.find("ready zero-copy"), std::string::npos) << r;
  for (int i = 0; i < 3; ++i) {
    // The writer built message i at SEGMENT+OFFSET in shared memory; the reader read it there.
    const std::string tag = "message " + std::to_string(i) + " at ";
    const size_t wp = w.find(tag), rp = r.find(tag);
    ASSERT_NE(wp, std::string::npos) << w;
    ASSERT_NE(rp, std::string::npos) << r;
    const std::string wat = w.substr(wp + tag.size(), w.find('\n', wp) - wp - tag.size());
    const std::string rat =
        r.substr(rp + tag.size(), r.find(' ', rp + tag.size()) - rp - tag.size());
    EXPECT_EQ(wat.rfind("/dev/shm/", 0), 0u)
        << "the writer did not build in shared memory: " << wat;
    EXPECT_EQ(rat, wat) << "reader:\n" << r << "writer:\n" << w;
    EXPECT_NE(r.find(tag + rat + " intact"), std::string::npos) << r;
  }
}

// The runtime itself, two processes of one graph: the source operator's builder writes each frame
// straight into a loaned shared-memory chunk, and the sink operator in the other process is handed
// that very chunk (the same /dev/shm segment and offset); nothing copies the message in between.
std::string WriteProfile(const std::string& name, const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()) + ".yaml"))
          .string();
  std::ofstream(path) << text;
  return path;
}
std::vector<std::string> Lines(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.rfind(prefix, 0) == 0) out.push_back(l.substr(prefix.size()));
  return out;
}

// Runs process `first.first` of `profile` for `first.second` seconds and, `gap` later, process
// `second.first` for `second.second` seconds (each a graph_dds_peer); returns their outputs.
std::pair<std::string, std::string> RunGraphPair(const std::string& profile,
                                                 std::pair<std::string, std::string> first,
                                                 std::chrono::milliseconds gap,
                                                 std::pair<std::string, std::string> second) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string out1 =
      (dir / ("graph_" + first.first + "_" + std::to_string(::getpid()) + ".txt")).string();
  const std::string out2 =
      (dir / ("graph_" + second.first + "_" + std::to_string(::getpid()) + ".txt")).string();
  const pid_t p1 = StartPeer({profile, first.first, first.second}, out1, DEIXIS_GRAPH_DDS_PEER);
  std::this_thread::sleep_for(gap);
  const pid_t p2 = StartPeer({profile, second.first, second.second}, out2, DEIXIS_GRAPH_DDS_PEER);
  int status = 0;
  waitpid(p1, &status, 0);
  waitpid(p2, &status, 0);
  return {Slurp(out1), Slurp(out2)};
}

// A test source in process a, a test sink in process b, on topic "frames".
std::string SourceSinkProfile(const std::string& name, const std::string& source_params,
                              const std::string& transport) {
  return WriteProfile(name, "name: " + name + R"(
hosts: {local: {address: 127.0.0.1}}
processes: {a: {host: local}, b: {host: local}}
operators:
  src: {type: test_source, process: a, outputs: {out: frames}, params: )" +
                                source_params + R"(}
  sink: {type: test_sink, process: b, inputs: {in: frames}}
executor: {mode: threaded}
transport: )" + transport + "\n");
}

TEST(DdsRuntime, AnOperatorBuildsInSharedMemoryAndTheOtherProcessReadsItInPlace) {
  if (RouDiRunning()) GTEST_SKIP() << "another RouDi runs on this host: this test starts its own";
  RouDi roudi;
  if (!roudi.up()) GTEST_SKIP() << "iox-roudi could not be started (apt-get install iceoryx)";
  const std::string profile = SourceSinkProfile(
      "zc", "{count: 1000, silent_after: 5, period_ms: 100, payload_bytes: 300000, start_ms: 1500}",
      "{domain: 46}");
  // b's reader is there first; a's source starts 1.5 s after its Open, once discovery is done.
  const auto [bs, as] =
      RunGraphPair(profile, {"b", "6"}, std::chrono::milliseconds(1000), {"a", "3.5"});
  const auto built = Lines(as, "src frame "), handed = Lines(bs, "sink frame ");
  ASSERT_EQ(built.size(), 5u) << as;
  ASSERT_EQ(handed.size(), 5u) << "process b:\n" << bs << "process a:\n" << as;
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_NE(built[i].find(" at /dev/shm/"), std::string::npos)
        << "not built in shared memory: " << built[i];
    EXPECT_EQ(handed[i], built[i]) << "frame " << i << " was not read where it was built";
  }
  EXPECT_NE(as.find("topic frames messages 5 path dds shared memory"), std::string::npos) << as;
  EXPECT_NE(bs.find("topic frames messages 5 path dds shared memory"), std::string::npos) << bs;
}

// A transient-local topic (the floor plane's QoS) goes over the network path even with shared
// memory there, and a reader that joins after the messages were sent gets the last `depth` of them.
TEST(DdsRuntime, ATransientLocalTopicReachesALateJoinerOverTheNetworkPath) {
  if (RouDiRunning()) GTEST_SKIP() << "another RouDi runs on this host: this test starts its own";
  RouDi roudi;
  if (!roudi.up()) GTEST_SKIP() << "iox-roudi could not be started (apt-get install iceoryx)";
  const std::string profile = SourceSinkProfile(
      "latched", "{count: 1000, silent_after: 6, period_ms: 50, payload_bytes: 100}",
      "{domain: 47, qos: {frames: {durability: transient_local, depth: 4}}}");
  // All six are sent before b starts: nobody listens then.
  const auto [as, bs] =
      RunGraphPair(profile, {"a", "7"}, std::chrono::milliseconds(2500), {"b", "3"});
  const auto handed = Lines(bs, "sink frame ");
  ASSERT_EQ(handed.size(), 4u) << "process b:\n" << bs << "process a:\n" << as;
  for (size_t i = 0; i < 4; ++i)
    EXPECT_EQ(handed[i].substr(0, 2), std::to_string(i + 2) + " ") << handed[i];
  EXPECT_NE(bs.find("path dds udp qos reliable, keep last 4, transient local"), std::string::npos)
      << bs;
  EXPECT_NE(as.find("path dds udp qos reliable, keep last 4, transient local"), std::string::npos)
      << as;
}

}  // namespace
}  // namespace deixis::graph::dds
