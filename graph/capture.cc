#include "graph/capture.h"

#include <fmt/format.h>

#include <algorithm>

#include "graph/invocation_log.h"
#include "messages/messages.h"
#include "messages/schemas.h"

namespace deixis::graph {

Status Recorder::Start(Executor& exec, const GraphSpec& spec, const Clock* clock,
                       bool virtual_clock, const std::vector<std::string>& topics,
                       const std::string& path, std::unique_ptr<Recorder>* out, Visualization* viz,
                       bool invocations) {
  auto r = std::unique_ptr<Recorder>(new Recorder());
  r->path_ = path;
  r->viz_ = viz;
  DEIXIS_RETURN_IF_ERROR(mcap::Writer::Open(path, "deixis", &r->w_));
  Recorder* self = r.get();
  for (const auto& t : spec.topics) {
    if (!topics.empty() && std::find(topics.begin(), topics.end(), t.name) == topics.end())
      continue;
    const uint8_t* bfbs = nullptr;
    size_t size = 0;
    if (!msg::BinarySchema(t.type, &bfbs, &size))
      return Internal(fmt::format("no binary schema for message type {}", t.type));
    const uint16_t schema = r->w_->AddSchema("deixis.msg." + t.type, "flatbuffer",
                                             std::vector<uint8_t>(bfbs, bfbs + size));
    const std::string producer = t.producer >= 0 ? spec.operators[t.producer].name : "runtime";
    const uint16_t channel = r->w_->AddChannel(
        schema, t.name, "flatbuffer",
        {{"type", t.type},
         {"producer", producer},
         {"clock", virtual_clock ? "virtual" : "steady"},
         {"start_ns",
          std::to_string(clock->NowNs())},  // the run's start: replay starts its clock there
         {"profile", spec.file}});
    Status st = exec.Tap(t.name, [self, channel, clock, type = t.type](const MessagePtr& m) {
      const msg::Header* h = msg::HeaderOf(m->data());
      const int64_t now = clock->NowNs();
      std::lock_guard<std::mutex> lk(self->mu_);
      if (!self->error_.ok()) return;
      self->error_ = self->w_->Write(
          channel, h ? static_cast<uint32_t>(h->seq()) : 0,
          static_cast<uint64_t>(std::max<int64_t>(now, 0)),
          h ? static_cast<uint64_t>(std::max<int64_t>(h->stamp_ns(), 0)) : 0, m->data(), m->size());
      if (self->viz_ != nullptr) self->WriteViz(type, m, now);
    });
    if (!st.ok()) {
      if (!topics.empty()) return st;  // asked for by name: it must be here
    }
  }
  for (const auto& name : topics)
    if (spec.TopicIndex(name) < 0)
      return InvalidArgument(fmt::format("no topic '{}' to record", name));
  if (invocations) {
    const RunReport before = exec.Report();
    r->log_metadata_ = {{"process", before.process},
                        {"mode", before.mode},
                        {"seed", std::to_string(spec.executor.seed)},
                        {"clock", virtual_clock ? "virtual" : "steady"},
                        {"start_ns", std::to_string(clock->NowNs())},
                        {"profile", spec.file}};
    DEIXIS_RETURN_IF_ERROR(exec.LogInvocations([self, clock](const OperatorSpec& op,
                                                             std::vector<uint8_t> batch) {
      const int64_t now = clock->NowNs();
      std::lock_guard<std::mutex> lk(self->mu_);
      if (!self->error_.ok()) return;
      auto it = self->log_channels_.find(op.name);
      if (it == self->log_channels_.end()) {
        auto md = self->log_metadata_;
        md["operator"] = op.name;
        md["operator_type"] =
            op.type;  // not "type": on the other channels that names the message type
        md["inputs"] = std::to_string(op.inputs.size());
        const uint16_t ch = self->w_->AddChannel(0, std::string(kInvocationTopicPrefix) + op.name,
                                                 std::string(kInvocationEncoding), md);
        it = self->log_channels_.emplace(op.name, std::make_pair(ch, 0u)).first;
      }
      const uint64_t t = static_cast<uint64_t>(std::max<int64_t>(now, 0));
      self->log_bytes_ += batch.size();
      self->error_ =
          self->w_->Write(it->second.first, it->second.second++, t, t, batch.data(), batch.size());
    }));
  }
  *out = std::move(r);
  return OkStatus();
}

void Recorder::WriteViz(std::string_view type, const MessagePtr& m, int64_t now) {
  std::vector<Visualization::Out> outs;
  viz_->Derive(type, m->data(), now, &outs);
  for (auto& o : outs) {
    auto it = viz_channels_.find(o.topic);
    if (it == viz_channels_.end()) {
      std::vector<uint8_t> bfbs;
      if (!viz_->Schema(o.schema, &bfbs)) {
        error_ = Internal(fmt::format("no binary schema for {}", o.schema));
        return;
      }
      const uint16_t schema = w_->AddSchema(o.schema, "flatbuffer", bfbs);
      it = viz_channels_
               .emplace(o.topic, w_->AddChannel(schema, o.topic, "flatbuffer",
                                                {{"visualization", "foxglove"}}))
               .first;
    }
    const uint64_t t = static_cast<uint64_t>(std::max<int64_t>(now, 0));
    error_ = w_->Write(it->second, viz_seq_[o.topic]++, t, t, o.data.data(), o.data.size());
    if (!error_.ok()) return;
  }
}

uint64_t Recorder::messages() const {
  std::lock_guard<std::mutex> lk(mu_);
  return w_->messages();
}

uint64_t Recorder::invocation_bytes() const {
  std::lock_guard<std::mutex> lk(mu_);
  return log_bytes_;
}

Status Recorder::Finish() {
  std::lock_guard<std::mutex> lk(mu_);
  Status st = w_->Close();
  return error_.ok() ? st : error_;
}

}  // namespace deixis::graph
