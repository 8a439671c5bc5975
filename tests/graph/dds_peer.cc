// A process of the DDS tests. `write` publishes `count` numbered messages of `size` bytes on
// `topic` (domain `domain`), each built straight into its loaned sample, and prints where each was
// built: "at SEGMENT+OFFSET" inside a /dev/shm mapping (zero copy), or "heap". `read` prints the
// same of each message it receives, and whether its bytes are the ones written.
// With ROUDI_CONFIG, that is the configuration the running RouDi was started with (its pools).
// `var`: the network path with the variable-size envelope of topics between hosts.
//   dds_peer write|read DOMAIN TOPIC SIZE COUNT shm|net|var [ROUDI_CONFIG]
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>

#include "graph/dds_transport.h"
#include "tests/graph/shm_maps.h"

int main(int argc, char** argv) {
  if (argc != 7 && argc != 8) return 2;
  const bool reading = std::string(argv[1]) == "read";
  ++argv;
  deixis::graph::dds::Options o;
  o.domain = static_cast<uint32_t>(std::atoi(argv[1]));
  o.shared_memory = std::string(argv[5]) == "shm";
  const bool variable = std::string(argv[5]) == "var";
  if (argc == 8) o.roudi_config = argv[6];
  const std::string topic = argv[2];
  const size_t size = std::strtoul(argv[3], nullptr, 10);
  const int count = std::atoi(argv[4]);
  std::unique_ptr<deixis::graph::dds::Participant> p;
  std::string warning;
  if (auto st = deixis::graph::dds::Participant::Create(o, &p, &warning); !st.ok()) {
    std::printf("error %s\n", st.message().c_str());
    return 1;
  }
  if (reading) {
    std::mutex mu;
    std::condition_variable cv;
    int got = 0;
    std::unique_ptr<deixis::graph::dds::Reader> r;
    auto st = p->CreateReader(
        topic, size,
        [&](deixis::graph::dds::Received m) {
          const uint8_t* d = m.data;
          const size_t n = m.size;
          std::string where = "heap";
          size_t off = 0;
          if (deixis::testing::ShmOffset(d, &where, &off)) where += "+" + std::to_string(off);
          bool same = n == size;
          for (size_t k = 0; same && k < n; ++k) same = d[k] == static_cast<uint8_t>(got + k);
          std::lock_guard<std::mutex> lk(mu);
          std::printf("message %d at %s %s\n", got, where.c_str(), same ? "intact" : "CHANGED");
          std::fflush(stdout);
          ++got;
          cv.notify_all();
        },
        &r, nullptr, {}, false, variable);
    if (!st.ok()) {
      std::printf("error %s\n", st.message().c_str());
      return 1;
    }
    std::printf("ready%s\n", r->zero_copy() ? " zero-copy" : "");
    std::fflush(stdout);
    std::unique_lock<std::mutex> lk(mu);
    cv.wait_for(lk, std::chrono::seconds(15), [&] { return got >= count; });
    return got >= count ? 0 : 1;
  }
  std::unique_ptr<deixis::graph::dds::Writer> w;
  std::string too_big;
  if (auto st = p->CreateWriter(topic, size, &w, {}, &too_big, variable); !st.ok()) {
    std::printf("error %s\n", st.message().c_str());
    return 1;
  }
  if (!too_big.empty()) std::printf("warning %s\n", too_big.c_str());
  std::printf("writer %s\n", w->zero_copy() ? "zero-copy" : "network");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery
  for (int i = 0; i < count; ++i) {
    uint8_t* data = nullptr;
    size_t cap = 0;
    if (!w->Loan(&data, &cap).ok()) return 1;
    uint8_t* msg = data + cap - size;  // built from the end, as a flatbuffers builder does
    for (size_t k = 0; k < size; ++k) msg[k] = static_cast<uint8_t>(i + k);
    std::string where = "heap";
    size_t off = 0;
    if (deixis::testing::ShmOffset(msg, &where, &off)) where += "+" + std::to_string(off);
    std::printf("message %d at %s\n", i, where.c_str());
    std::fflush(stdout);
    if (!w->Publish(size).ok()) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return 0;
}
