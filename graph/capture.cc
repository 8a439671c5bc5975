#include "graph/capture.h"

#include <fmt/format.h>

#include <algorithm>

#include "messages/messages.h"
#include "messages/schemas.h"

namespace deixis::graph {

Status Recorder::Start(Executor& exec, const GraphSpec& spec, const Clock* clock, bool virtual_clock,
                       const std::vector<std::string>& topics, const std::string& path, std::unique_ptr<Recorder>* out) {
  auto r = std::unique_ptr<Recorder>(new Recorder());
  r->path_ = path;
  DEIXIS_RETURN_IF_ERROR(mcap::Writer::Open(path, "deixis", &r->w_));
  Recorder* self = r.get();
  for (const auto& t : spec.topics) {
    if (!topics.empty() && std::find(topics.begin(), topics.end(), t.name) == topics.end()) continue;
    const uint8_t* bfbs = nullptr;
    size_t size = 0;
    if (!msg::BinarySchema(t.type, &bfbs, &size)) return Internal(fmt::format("no binary schema for message type {}", t.type));
    const uint16_t schema = r->w_->AddSchema("deixis.msg." + t.type, "flatbuffer", std::vector<uint8_t>(bfbs, bfbs + size));
    const std::string producer = t.producer >= 0 ? spec.operators[t.producer].name : "runtime";
    const uint16_t channel = r->w_->AddChannel(
        schema, t.name, "flatbuffer",
        {{"type", t.type},
         {"producer", producer},
         {"clock", virtual_clock ? "virtual" : "steady"},
         {"start_ns", std::to_string(clock->NowNs())},  // the run's start: replay starts its clock there
         {"profile", spec.file}});
    Status st = exec.Tap(t.name, [self, channel, clock](const MessagePtr& m) {
      const msg::Header* h = msg::HeaderOf(m->data());
      const int64_t now = clock->NowNs();
      std::lock_guard<std::mutex> lk(self->mu_);
      if (!self->error_.ok()) return;
      self->error_ = self->w_->Write(channel, h ? static_cast<uint32_t>(h->seq()) : 0, static_cast<uint64_t>(std::max<int64_t>(now, 0)),
                                     h ? static_cast<uint64_t>(std::max<int64_t>(h->stamp_ns(), 0)) : 0, m->data(), m->size());
    });
    if (!st.ok()) {
      if (!topics.empty()) return st;  // asked for by name: it must be here
    }
  }
  for (const auto& name : topics)
    if (spec.TopicIndex(name) < 0) return InvalidArgument(fmt::format("no topic '{}' to record", name));
  *out = std::move(r);
  return OkStatus();
}

uint64_t Recorder::messages() const {
  std::lock_guard<std::mutex> lk(mu_);
  return w_->messages();
}

Status Recorder::Finish() {
  std::lock_guard<std::mutex> lk(mu_);
  Status st = w_->Close();
  return error_.ok() ? st : error_;
}

}  // namespace deixis::graph
