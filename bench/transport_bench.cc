// One-way latency of a message from one process to another on this host, by payload size, over
// Cyclone DDS shared memory (zero copy: built in a loaned chunk, read in place) and over loopback
// UDP, back to back and paced at 30 Hz; beside the in-process hand-over by reference (a shared
// buffer handed to a waiting thread, what the threaded executor does). One run, one table, and an
// SVG plot. The writer stamps the steady clock into the payload as the last step before writing;
// the reader reads the clock first thing in its callback (CLOCK_MONOTONIC is one clock for all
// processes of a host).
//
//   build/bench/transport_bench [--count N] [--svg FILE]
// It starts its own iceoryx RouDi (with pools for these sizes) unless one runs.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "graph/dds_transport.h"

extern char** environ;

namespace {

using namespace deixis::graph;

int64_t Now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

const size_t kSizes[] = {64, 4096, 65536, 524288, 2097152};
constexpr int kPacedCount = 30;  // one second at 30 Hz

struct Stats {
  int64_t p50 = 0, p99 = 0;
  size_t n = 0;
};
Stats Summarize(std::vector<int64_t> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.p50 = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<size_t>(v.size() * 0.99))];
  return s;
}

// Messages sent (and not measured) before the measured ones: in shared memory every chunk of the
// pools gets touched once (a first touch of a shared-memory page faults in both processes), as in
// a system that has been running for a while; over UDP a few (more would only flood the socket).
int Warmup(bool shm) { return shm ? 48 : 4; }

// The reader process: prints one latency (ns) per message received after the warm-up, then exits.
// `inline_delivery`: taken on DDS's own thread as it arrives; else on the reader's thread.
int Reader(uint32_t domain, bool shm, size_t size, int count, bool inline_delivery) {
  dds::Options o;
  o.domain = domain;
  o.shared_memory = shm;
  std::unique_ptr<dds::Participant> p;
  if (!dds::Participant::Create(o, &p, nullptr).ok()) return 1;
  std::mutex mu;
  std::condition_variable cv;
  std::vector<int64_t> lat;
  std::unique_ptr<dds::Reader> r;
  if (!p->CreateReader(
            "bench", size,
            [&](dds::Received m) {
              const int64_t now = Now();
              const uint8_t* d = m.data;
              int64_t sent = 0;
              std::memcpy(&sent, d, sizeof sent);
              std::lock_guard<std::mutex> lk(mu);
              lat.push_back(now - sent);
              cv.notify_all();
            },
            &r, nullptr, {}, inline_delivery)
           .ok())
    return 1;
  std::printf("ready %d\n", r->zero_copy() ? 1 : 0);
  std::fflush(stdout);
  std::unique_lock<std::mutex> lk(mu);
  const int warmup = Warmup(shm);
  cv.wait_for(lk, std::chrono::seconds(30),
              [&] { return static_cast<int>(lat.size()) >= warmup + count; });
  for (size_t i = static_cast<size_t>(warmup); i < lat.size(); ++i)
    std::printf("%lld\n", static_cast<long long>(lat[i]));
  return 0;
}

pid_t Spawn(const std::vector<std::string>& args, const std::string& out) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!out.empty())
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  if (posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}
std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// One path and size: `count` messages back to back, then kPacedCount at 30 Hz.
bool Measure(const char* self, uint32_t domain, bool shm, bool inline_delivery, size_t size,
             int count, Stats* b2b, Stats* paced, bool* zero_copy) {
  const std::string out =
      (std::filesystem::temp_directory_path() / fmt::format("transport_bench_{}.txt", ::getpid()))
          .string();
  const pid_t reader =
      Spawn({self, "--reader", std::to_string(domain), shm ? "shm" : "net", std::to_string(size),
             std::to_string(count + kPacedCount), inline_delivery ? "inline" : "thread"},
            out);
  for (int i = 0; i < 100 && Slurp(out).find("ready") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  dds::Options o;
  o.domain = domain;
  o.shared_memory = shm;
  std::unique_ptr<dds::Participant> p;
  std::unique_ptr<dds::Writer> w;
  if (!dds::Participant::Create(o, &p, nullptr).ok() || !p->CreateWriter("bench", size, &w).ok())
    return false;
  // Zero copy only when both ends say so: the writer loans shared-memory chunks and the reader
  // (another process) reads them in place ("ready 1"); flat latency alone proves neither.
  const std::string ready = Slurp(out);
  const size_t at = ready.find("ready ");
  const bool reader_zero_copy =
      at != std::string::npos && at + 6 < ready.size() && ready[at + 6] == '1';
  *zero_copy = w->zero_copy() && reader_zero_copy;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery
  auto send = [&](int i) {
    uint8_t* d = nullptr;
    size_t cap = 0;
    if (!w->Loan(&d, &cap).ok()) return;
    uint8_t* m = d + cap - size;
    m[size - 1] = static_cast<uint8_t>(i);  // the payload is written in place, not copied
    const int64_t t = Now();
    std::memcpy(m, &t, sizeof t);
    (void)w->Publish(size);
  };
  for (int i = -Warmup(shm); i < count; ++i) {
    send(i);
    // Back to back, but leaving the reader the time to take each (keep-last 8 would overwrite):
    // the same gap for every size in shared memory, a longer one for UDP's large messages.
    std::this_thread::sleep_for(std::chrono::microseconds(!shm && size >= 524288 ? 3000 : 300));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kPacedCount; ++i) {
    std::this_thread::sleep_until(start + std::chrono::microseconds(33333 * i));
    send(count + i);
  }
  int status = 0;
  waitpid(reader, &status, 0);
  std::vector<int64_t> all;
  const std::string text = Slurp(out);
  size_t pos = text.find('\n');
  while (pos != std::string::npos && pos + 1 < text.size()) {
    const size_t next = text.find('\n', pos + 1);
    all.push_back(std::stoll(text.substr(pos + 1, next - pos - 1)));
    pos = next;
  }
  const size_t nb = std::min(all.size(), static_cast<size_t>(count));
  *b2b = Summarize(std::vector<int64_t>(all.begin(), all.begin() + static_cast<long>(nb)));
  *paced = Summarize(std::vector<int64_t>(all.begin() + static_cast<long>(nb), all.end()));
  return true;
}

// In process: a shared buffer handed to a thread waiting on a condition variable.
void InProcess(size_t size, int count, Stats* b2b, Stats* paced) {
  std::mutex mu;
  std::condition_variable cv;
  std::shared_ptr<const std::vector<uint8_t>> slot;
  std::vector<int64_t> lat;
  bool done = false;
  std::thread consumer([&] {
    std::unique_lock<std::mutex> lk(mu);
    for (;;) {
      cv.wait(lk, [&] { return slot != nullptr || done; });
      if (slot == nullptr) return;
      const int64_t now = Now();
      int64_t sent = 0;
      std::memcpy(&sent, slot->data(), sizeof sent);
      lat.push_back(now - sent);
      slot.reset();
    }
  });
  std::vector<std::shared_ptr<std::vector<uint8_t>>> buffers;
  for (int i = 0; i < 4; ++i) buffers.push_back(std::make_shared<std::vector<uint8_t>>(size));
  auto send = [&](int i) {
    auto& b = buffers[i % 4];
    const int64_t t = Now();
    std::memcpy(b->data(), &t, sizeof t);
    {
      std::lock_guard<std::mutex> lk(mu);
      slot = b;
    }
    cv.notify_one();
  };
  for (int i = 0; i < count; ++i) {
    send(i);
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  const size_t nb = [&] {
    std::lock_guard<std::mutex> lk(mu);
    return lat.size();
  }();
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kPacedCount; ++i) {
    std::this_thread::sleep_until(start + std::chrono::microseconds(33333 * i));
    send(i);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  {
    std::lock_guard<std::mutex> lk(mu);
    done = true;
  }
  cv.notify_one();
  consumer.join();
  *b2b = Summarize(std::vector<int64_t>(lat.begin(), lat.begin() + static_cast<long>(nb)));
  *paced = Summarize(std::vector<int64_t>(lat.begin() + static_cast<long>(nb), lat.end()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 7 && std::string(argv[1]) == "--reader")
    return Reader(static_cast<uint32_t>(std::atoi(argv[2])), std::string(argv[3]) == "shm",
                  std::strtoul(argv[4], nullptr, 10), std::atoi(argv[5]),
                  std::string(argv[6]) == "inline");
  int count = 200;
  std::string svg_path;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--count")
      count = std::atoi(argv[++i]);
    else if (std::string(argv[i]) == "--svg")
      svg_path = argv[++i];
  }
  // Our own RouDi, with a pool for each size class, unless one runs.
  pid_t roudi = -1;
  const std::string cfg =
      (std::filesystem::temp_directory_path() / "transport_bench_roudi.toml").string();
  if (!dds::RouDiRunning()) {
    std::ofstream(cfg) << dds::RouDiConfig({4096, 65536, 524288, 2097152}, 32);
    roudi = Spawn({"iox-roudi", "-c", cfg, "-l", "error"}, "/dev/null");
    for (int i = 0; i < 50 && !dds::RouDiRunning(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  struct Row {
    std::string path;
    size_t size;
    Stats b2b{}, paced{};
    bool zero_copy = false;
  };
  std::vector<Row> rows;
  uint32_t domain = 60;
  for (size_t size : kSizes) {
    Row in{"in-process (by reference)", size};
    InProcess(size, count, &in.b2b, &in.paced);
    in.zero_copy = true;
    rows.push_back(in);
    // What the runtime does (delivery on DDS's thread), and a reader with a thread of its own
    // (what it does for a topic whose subscriber's queue may block), side by side.
    struct Path {
      const char* name;
      bool shm, inline_delivery;
    };
    for (const Path& p :
         {Path{"DDS shared memory", true, true}, Path{"DDS shared memory, thread", true, false},
          Path{"DDS UDP loopback", false, true}}) {
      Row r{p.name, size};
      if (!Measure(argv[0], domain++, p.shm, p.inline_delivery, size,
                   !p.shm && size >= 524288 ? count / 4 : count, &r.b2b, &r.paced, &r.zero_copy))
        std::fprintf(stderr, "transport_bench: %s %zu failed\n", r.path.c_str(), size);
      rows.push_back(r);
    }
  }
  std::printf("one-way latency, µs (p50 / p99, messages received); this host, one run\n");
  std::printf("%-26s %9s %24s %24s %s\n", "path", "payload", "back to back", "paced 30 Hz", "");
  for (const auto& r : rows)
    std::printf("%-26s %9zu %9.1f / %8.1f (%3zu) %9.1f / %8.1f (%3zu) %s\n", r.path.c_str(), r.size,
                r.b2b.p50 / 1e3, r.b2b.p99 / 1e3, r.b2b.n, r.paced.p50 / 1e3, r.paced.p99 / 1e3,
                r.paced.n,
                r.path.rfind("DDS shared", 0) == 0
                    ? (r.zero_copy ? "zero-copy" : "NOT zero-copy (no RouDi?)")
                    : "");
  if (!svg_path.empty()) {
    // p50 and p99 by payload size (log-log), one line per path and mode.
    const int W = 720, H = 420, L = 70, B = 50;
    std::string svg = fmt::format(
        "<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}' font-family='sans-serif' "
        "font-size='11'>"
        "<text x='{}' y='16' font-size='13'>one-way latency by payload (p50 solid, p99 dashed), "
        "log-log</text>",
        W, H, L);
    auto x = [&](size_t s) {
      return L + (std::log2(static_cast<double>(s)) - 6) / (21 - 6) * (W - L - 20);
    };
    auto y = [&](double us) {
      return H - B - (std::log10(std::max(us, 1.0)) - 0) / 5.0 * (H - B - 30);
    };
    for (double us : {1.0, 10.0, 100.0, 1000.0, 10000.0, 100000.0})
      svg += fmt::format(
          "<line x1='{}' x2='{}' y1='{:.1f}' y2='{:.1f}' stroke='#ddd'/><text x='4' "
          "y='{:.1f}'>{:g} µs</text>",
          L, W - 20, y(us), y(us), y(us) + 4, us);
    for (size_t s : kSizes)
      svg += fmt::format("<text x='{:.1f}' y='{}' text-anchor='middle'>{}</text>", x(s), H - B + 16,
                         s >= 1048576 ? fmt::format("{} MiB", s >> 20)
                         : s >= 1024  ? fmt::format("{} KiB", s >> 10)
                                      : fmt::format("{} B", s));
    const char* colors[] = {"#2a7", "#27c", "#8ad", "#c52"};
    const char* names[] = {"in-process (by reference)", "DDS shared memory",
                           "DDS shared memory, thread", "DDS UDP loopback"};
    for (int k = 0; k < 4; ++k)
      for (int mode = 0; mode < 2; ++mode)
        for (int q = 0; q < 2; ++q) {
          std::string pts;
          for (const auto& r : rows)
            if (r.path == names[k]) {
              const Stats& s = mode == 0 ? r.b2b : r.paced;
              if (s.n)
                pts += fmt::format("{:.1f},{:.1f} ", x(r.size), y((q == 0 ? s.p50 : s.p99) / 1e3));
            }
          svg += fmt::format("<polyline points='{}' fill='none' stroke='{}' stroke-width='{}' {}/>",
                             pts, colors[k], mode == 0 ? 2 : 1,
                             q == 1 ? "stroke-dasharray='4 3'" : "");
        }
    for (int k = 0; k < 4; ++k)
      svg +=
          fmt::format("<text x='{}' y='{}' fill='{}'>{} (thick: back to back, thin: 30 Hz)</text>",
                      L + 10, 36 + 14 * k, colors[k], names[k]);
    svg += "</svg>\n";
    std::ofstream(svg_path) << svg;
    std::printf("plot: %s\n", svg_path.c_str());
  }
  std::fflush(stdout);
  if (roudi > 0) {
    // RouDi, when it stops, kills the processes still registered with it, and this one is (an
    // iceoryx registration lasts as long as the process): a child stops RouDi once we are gone.
    if (fork() == 0) {
      for (int i = 0; i < 50 && getppid() != 1 && kill(getppid(), 0) == 0; ++i) usleep(20000);
      kill(roudi, SIGTERM);
      _exit(0);
    }
    _exit(0);
  }
  return 0;
}
