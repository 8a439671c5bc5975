// In-process hop: publish -> subscriber callback, by payload size, for both executor modes (and the
// threaded one with run to completion off), on the steady clock. The publisher stamps the message
// as the last step before Emit; the subscriber reads the steady clock first thing in Process. A
// copy baseline (what one memcpy of the payload would add) is measured in the same run for
// comparison.
//
//   build/bench/hop_bench [--frames N] [--json FILE]
#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graph/executor.h"
#include "graph/histogram.h"
#include "graph/profile.h"
#include "graph/registry.h"

namespace {

using namespace deixis;

int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

graph::Histogram* g_hist = nullptr;
double g_period_ms = 0.5;
// Zero copy, checked rather than inferred from flat latencies: for every frame, the last byte of
// the source's builder before Emit (a flatbuffers builder writes from the end of its buffer) and
// the last byte of the buffer the sink was handed. They are the same address when nothing copied.
std::mutex g_mu;
std::vector<const uint8_t*> g_built, g_handed;

class HopSource final : public graph::Operator {
 public:
  static constexpr graph::Output<msg::DepthFrame> kOut{"out", "frames"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("bench_hop_source", "bench: stamped frames")
        .Out(kOut)
        .Int("count", 1000, 1, 1 << 30, "", "frames")
        .Int("payload_bytes", 64, 0, 64 << 20, "B", "payload")
        .Double("period_ms", 1, 0.001, 1000, "ms", "pace")
        .Build();
  }
  explicit HopSource(const graph::Params& p)
      : count_(p.GetInt("count")),
        bytes_(p.GetInt("payload_bytes")),
        period_ns_(static_cast<int64_t>(p.GetDouble("period_ms") * 1e6)) {}
  Status Open(graph::Context& ctx) override {
    t0_ = ctx.NowNs();
    ctx.ScheduleAt(t0_);
    return OkStatus();
  }
  Status OnTimer(graph::Context& ctx) override {
    if (n_ >= count_) return EndOfStream();
    auto& fbb = ctx.builder(kOut);
    uint8_t* data = nullptr;
    auto vec = fbb.CreateUninitializedVector(static_cast<size_t>(bytes_ / 2), 2, &data);
    std::memset(data, static_cast<int>(n_), static_cast<size_t>(bytes_ / 2) * 2);
    auto hdr = ctx.MakeHeader(kOut, SteadyNs());  // the publish instant
    const auto frame =
        msg::CreateDepthFrame(fbb, hdr, static_cast<uint32_t>(n_), 0, 0, nullptr,
                              flatbuffers::Offset<flatbuffers::Vector<uint16_t>>(vec));
    {
      std::lock_guard<std::mutex> lk(g_mu);
      g_built[static_cast<size_t>(n_)] = fbb.GetCurrentBufferPointer() + fbb.GetSize() - 1;
    }
    ctx.Emit(kOut, frame);
    ++n_;
    ctx.ScheduleAt(t0_ + n_ * period_ns_);
    return OkStatus();
  }

 private:
  int64_t count_, bytes_, period_ns_, n_ = 0, t0_ = 0;
};
DEIXIS_REGISTER_OPERATOR(HopSource);

class HopSink final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::DepthFrame> kIn{"in", "frames"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("bench_hop_sink", "bench: measures the hop").In(kIn).Build();
  }
  explicit HopSink(const graph::Params&) {}
  Status Process(graph::Context& ctx) override {
    const int64_t now = SteadyNs();
    const msg::DepthFrame* f = ctx.Get(kIn);
    if (f->frame_index() >= 10) g_hist->Add(now - f->header()->stamp_ns());  // skip warm-up
    std::lock_guard<std::mutex> lk(g_mu);
    if (f->frame_index() < g_handed.size())
      g_handed[f->frame_index()] = ctx.input()->data() + ctx.input()->size() - 1;
    return OkStatus();
  }
};
DEIXIS_REGISTER_OPERATOR(HopSink);

struct Row {
  std::string mode;
  int64_t bytes;
  int64_t p50, p99, max;
  int zero_copy_frames = -1, frames = 0;  // handed the builder's own buffer; -1: not a hop
};

Row Measure(const std::string& mode, int64_t bytes, int frames) {
  const std::string yaml =
      fmt::format(R"(
operators:
  src: {{type: bench_hop_source, params: {{count: {}, payload_bytes: {}, period_ms: {}}}, outputs: {{out: frames}}}}
  sink: {{type: bench_hop_sink, inputs: {{in: {{topic: frames, queue: 64, policy: block}}}}}}
executor: {{mode: {}, trace: true}}
)",
                  frames, bytes, g_period_ms, mode == "single" ? "single" : "threaded");
  const std::string path = fmt::format("/tmp/deixis-hop-bench-{}.yaml", ::getpid());
  std::ofstream(path) << yaml;
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  if (!graph::LoadProfile(path, graph::Registry::Global(), &spec, &errors)) {
    for (auto& e : errors) fmt::print(stderr, "{}\n", e.ToString());
    std::exit(1);
  }
  graph::SteadyClock clock;
  graph::ExecutorOptions opt;
  opt.clock = &clock;
  opt.mode = mode == "single" ? graph::ExecutorOptions::Mode::kSingle
                              : graph::ExecutorOptions::Mode::kThreaded;
  // "threaded": the default, a cheap idle consumer run to completion by the producer's worker;
  // "threaded, woken": every operator on its own thread, woken through its condition variable.
  opt.run_to_completion = mode != "threaded, woken";
  std::unique_ptr<graph::Executor> exec;
  if (!graph::Executor::Create(spec, graph::Registry::Global(), opt, &exec).ok()) std::exit(1);
  graph::Histogram h;
  g_hist = &h;
  g_built.assign(static_cast<size_t>(frames), nullptr);
  g_handed.assign(static_cast<size_t>(frames), nullptr);
  if (!exec->Run().ok()) std::exit(1);
  std::remove(path.c_str());
  int same = 0;
  for (int i = 0; i < frames; ++i) same += g_built[i] != nullptr && g_built[i] == g_handed[i];
  return {mode, bytes, h.Quantile(0.5), h.Quantile(0.99), h.max(), same, frames};
}

// What a copying transport would add: one memcpy of the payload (same sizes, same machine).
Row CopyBaseline(int64_t bytes, int reps) {
  std::vector<uint8_t> src(static_cast<size_t>(bytes), 7), dst(static_cast<size_t>(bytes));
  graph::Histogram h;
  for (int i = 0; i < reps; ++i) {
    src[static_cast<size_t>(i) % src.size()] = static_cast<uint8_t>(i);
    const int64_t t0 = SteadyNs();
    std::memcpy(dst.data(), src.data(), src.size());
    const int64_t t1 = SteadyNs();
    h.Add(t1 - t0);
  }
  return {"memcpy (reference)", bytes, h.Quantile(0.5), h.Quantile(0.99), h.max()};
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 2000;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      frames = std::stoi(argv[++i]);
    else if (a == "--json" && i + 1 < argc)
      json_path = argv[++i];
    else if (a == "--period-ms" && i + 1 < argc)
      g_period_ms = std::stod(argv[++i]);
    else {
      fmt::print(stderr, "usage: hop_bench [--frames N] [--json FILE]\n");
      return 2;
    }
  }
  const std::vector<int64_t> sizes = {64, 64 << 10, 512 << 10};
  std::vector<Row> rows;
  for (const char* mode : {"single", "threaded", "threaded, woken"})
    for (int64_t b : sizes) rows.push_back(Measure(mode, b, frames));
  for (int64_t b : sizes) rows.push_back(CopyBaseline(b, frames));

  fmt::print("in-process hop, publish -> subscriber callback ({} frames at 2 kHz, steady clock)\n",
             frames);
  fmt::print("{:<20} {:>10} {:>10} {:>10} {:>10}  {}\n", "mode", "payload", "p50 us", "p99 us",
             "max us", "zero copy (frames handed the builder's own buffer)");
  nlohmann::json j = nlohmann::json::array();
  bool copied = false;
  for (const Row& r : rows) {
    fmt::print("{:<20} {:>10} {:>10.2f} {:>10.2f} {:>10.2f}  {}\n", r.mode, r.bytes, r.p50 / 1e3,
               r.p99 / 1e3, r.max / 1e3,
               r.zero_copy_frames < 0 ? std::string("-")
                                      : fmt::format("{} / {}", r.zero_copy_frames, r.frames));
    nlohmann::json row{{"mode", r.mode},
                       {"payload_bytes", r.bytes},
                       {"p50_us", r.p50 / 1e3},
                       {"p99_us", r.p99 / 1e3},
                       {"max_us", r.max / 1e3}};
    if (r.zero_copy_frames >= 0)
      row["zero_copy_frames"] = r.zero_copy_frames, row["frames"] = r.frames;
    copied = copied || (r.zero_copy_frames >= 0 && r.zero_copy_frames != r.frames);
    j.push_back(row);
  }
  for (const char* mode : {"single", "threaded", "threaded, woken"}) {
    const Row *small = nullptr, *large = nullptr;
    for (const Row& r : rows)
      if (r.mode == mode) {
        if (r.bytes == sizes.front()) small = &r;
        if (r.bytes == sizes.back()) large = &r;
      }
    fmt::print("{}: p50 at 512 KiB / p50 at 64 B = {:.2f}\n", mode,
               static_cast<double>(large->p50) / static_cast<double>(small->p50));
  }
  if (!json_path.empty()) std::ofstream(json_path) << j.dump(2) << "\n";
  if (copied) {
    fmt::print(stderr, "hop_bench: a subscriber was handed a copy, not the publisher's buffer\n");
    return 1;
  }
  return 0;
}
