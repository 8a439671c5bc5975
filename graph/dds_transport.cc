// The one translation unit with Cyclone DDS in it (graph/dds_transport.h).
#include "graph/dds_transport.h"

#include <dds/dds.h>
#include <dds/ddsc/dds_loan_api.h>  // dds.h does not include it: without it the loan calls compile as implicit declarations
#include <dds/ddsi/ddsi_serdata.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <grp.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

#include "envelope.h"  // idlc's, in the build folder
#include "messages/messages.h"

namespace deixis::graph::dds {

namespace {

const dds_topic_descriptor_t* kDescriptors[] = {
    &deixis_dds_Envelope4K_desc, &deixis_dds_Envelope64K_desc, &deixis_dds_Envelope512K_desc,
    &deixis_dds_Envelope2M_desc};
const size_t kSampleSizes[] = {sizeof(deixis_dds_Envelope4K), sizeof(deixis_dds_Envelope64K),
                               sizeof(deixis_dds_Envelope512K), sizeof(deixis_dds_Envelope2M)};
static_assert(sizeof(deixis_dds_Envelope4K::data) == kSizeClasses[0]);
static_assert(sizeof(deixis_dds_Envelope2M::data) == kSizeClasses[3]);
constexpr size_t kHeader = 8;  // offset and size before data[] in every envelope

// All envelopes share the layout {uint32 offset; uint32 size; octet data[N]}.
struct EnvelopeView {
  uint32_t offset, size;
  uint8_t data[1];
};

Status DdsError(const std::string& what, dds_return_t rc) {
  return Internal(fmt::format("DDS: {}: {}", what, dds_strretcode(rc)));
}

dds_qos_t* MessageQos(const TopicQos& t, bool network_only = false) {
  // Shared memory allows only volatile, keep-last at most 16 and no DDS deadline: the runtime
  // monitors deadlines itself from the headers' stamps.
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, t.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, t.depth);
  dds_qset_durability(q,
                      t.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (t.transient_local)
    dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, t.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC,
                      DDS_SECS(2));  // a lost writer is known within 2 s
  // A topic shared memory cannot carry is kept off it explicitly: Cyclone takes an entity to
  // iceoryx only with an infinite DDS deadline, so a finite one (a year: never missed) sends it
  // over the network path. Both ends get it, so their QoS stay compatible.
  if (network_only || !SharedMemoryCanCarry(t)) dds_qset_deadline(q, DDS_SECS(365LL * 24 * 3600));
  return q;
}

int Matched(dds_entity_t w) {
  dds_publication_matched_status_t st{};
  return dds_get_publication_matched_status(w, &st) == DDS_RETCODE_OK
             ? static_cast<int>(st.current_count)
             : 0;
}

class DdsWriter final : public Writer {
 public:
  DdsWriter(dds_entity_t w, int cls, std::string topic)
      : w_(w), cls_(cls), topic_(std::move(topic)) {
    zero_copy_ = dds_is_loan_available(w_);
    if (!zero_copy_) heap_.resize(kSampleSizes[cls_]);
  }
  ~DdsWriter() override { dds_delete(w_); }
  bool zero_copy() const override { return zero_copy_; }
  int MatchedReaders() const override { return Matched(w_); }
  Status Loan(uint8_t** data, size_t* capacity) override {
    if (loaned_ != nullptr) {  // not yet published: the same one
      *data = loaned_->data;
      *capacity = kSizeClasses[cls_];
      return OkStatus();
    }
    void* sample = nullptr;
    if (zero_copy_) {
      if (dds_return_t rc = dds_loan_sample(w_, &sample); rc != DDS_RETCODE_OK)
        return DdsError(fmt::format("loaning a sample on {}", topic_), rc);
    } else {
      sample = heap_.data();
    }
    loaned_ = static_cast<EnvelopeView*>(sample);
    *data = loaned_->data;
    *capacity = kSizeClasses[cls_];
    return OkStatus();
  }
  Status Publish(size_t size) override {
    return PublishAt(kSizeClasses[cls_] - std::min(size, kSizeClasses[cls_]), size);
  }
  // The message lies at `offset` in the loaned envelope's data.
  Status PublishAt(size_t offset, size_t size) {
    if (loaned_ == nullptr)
      return FailedPrecondition(fmt::format("topic {}: nothing loaned to publish", topic_));
    if (size > kSizeClasses[cls_])
      return InvalidArgument(
          fmt::format("topic {}: a {} byte message does not fit its {} byte envelope", topic_, size,
                      kSizeClasses[cls_]));
    loaned_->offset = static_cast<uint32_t>(offset);
    loaned_->size = static_cast<uint32_t>(size);
    EnvelopeView* s = loaned_;
    loaned_ = nullptr;
    if (dds_return_t rc = dds_write(w_, s); rc != DDS_RETCODE_OK)
      return DdsError(fmt::format("writing on {}", topic_), rc);
    return OkStatus();
  }
  Status Write(const uint8_t* data, size_t size) override {
    if (size > kSizeClasses[cls_])
      return InvalidArgument(
          fmt::format("topic {}: a {} byte message does not fit its {} byte envelope", topic_, size,
                      kSizeClasses[cls_]));
    uint8_t* buf = nullptr;
    size_t cap = 0;
    DEIXIS_RETURN_IF_ERROR(Loan(&buf, &cap));
    // At an 8-aligned offset (the reader refuses a misaligned one: flatbuffers reads its tables in
    // place), as near the end as that allows.
    const size_t offset = (cap - size) & ~size_t{7};
    std::memcpy(buf + offset, data, size);
    return PublishAt(offset, size);
  }

 private:
  dds_entity_t w_;
  int cls_;
  std::string topic_;
  bool zero_copy_ = false;
  std::vector<uint8_t> heap_;
  EnvelopeView* loaned_ = nullptr;
};

// The writer of a topic read on other hosts: each sample holds only the message's bytes
// (EnvelopeVar), which the sequence points at, so DDS serializes exactly those onto the wire.
class DdsVariableWriter final : public Writer {
 public:
  DdsVariableWriter(dds_entity_t w, int cls, std::string topic)
      : w_(w), capacity_(kSizeClasses[cls]), topic_(std::move(topic)), heap_(capacity_) {}
  ~DdsVariableWriter() override { dds_delete(w_); }
  bool zero_copy() const override { return false; }
  int MatchedReaders() const override { return Matched(w_); }
  Status Loan(uint8_t** data, size_t* capacity) override {
    *data = heap_.data();
    *capacity = capacity_;
    return OkStatus();
  }
  Status Publish(size_t size) override {
    if (size > capacity_) return TooBig(size);
    return Write(heap_.data() + capacity_ - size, size);
  }
  Status Write(const uint8_t* data, size_t size) override {
    if (size > capacity_) return TooBig(size);
    deixis_dds_EnvelopeVar sample{};
    sample.data._maximum = sample.data._length = static_cast<uint32_t>(size);
    sample.data._buffer = const_cast<uint8_t*>(data);  // read, never freed: _release stays false
    sample.data._release = false;
    if (dds_return_t rc = dds_write(w_, &sample); rc != DDS_RETCODE_OK)
      return DdsError(fmt::format("writing on {}", topic_), rc);
    return OkStatus();
  }

 private:
  Status TooBig(size_t size) const {
    return InvalidArgument(
        fmt::format("topic {}: a {} byte message is larger than its topic's {} bytes", topic_, size,
                    capacity_));
  }
  dds_entity_t w_;
  size_t capacity_;
  std::string topic_;
  std::vector<uint8_t> heap_;
};

// A reader's listener: liveliness changes of its writers, for its owner; and, with inline
// delivery, the arrival of data.
class DdsReader;
struct ReaderListener {
  std::function<void(bool)> fn;
  std::atomic<DdsReader*> reader{nullptr};  // listener mode: Drain on DDS's delivering thread
  static void OnData(dds_entity_t, void* arg);
  static void OnChanged(dds_entity_t, const dds_liveliness_changed_status_t status, void* arg) {
    auto* self = static_cast<ReaderListener*>(arg);
    if (!self->fn) return;
    if (status.alive_count == 0 && status.alive_count_change < 0)
      self->fn(false);
    else if (status.alive_count_change > 0 && status.alive_count == 1)
      self->fn(true);
  }
};

class DdsReader final : public Reader {
 public:
  DdsReader(dds_entity_t participant, dds_entity_t r, int cls, std::function<void(Received)> fn,
            std::unique_ptr<ReaderListener> sink, bool inline_delivery, bool variable_size)
      : r_(r), cls_(cls), variable_(variable_size), fn_(std::move(fn)), sink_(std::move(sink)) {
    zero_copy_ = dds_is_shared_memory_available(r_);
    if (inline_delivery) {
      sink_->reader.store(this);
      DrainNow();  // what arrived before the listener could reach this reader
      return;
    }
    ws_ = dds_create_waitset(participant);
    cond_ = dds_create_readcondition(r_, DDS_ANY_STATE);
    stop_ = dds_create_guardcondition(participant);
    dds_waitset_attach(ws_, cond_, 0);
    dds_waitset_attach(ws_, stop_, 1);
    thread_ = std::thread([this] { Loop(); });
  }
  ~DdsReader() override {
    Stop();
    if (ws_ != 0) {
      dds_delete(ws_);
      dds_delete(cond_);
      dds_delete(stop_);
    }
    dds_delete(r_);
  }
  bool zero_copy() const override { return zero_copy_; }
  void DrainNow() {
    std::lock_guard<std::mutex> lk(drain_mu_);  // the constructor's Drain may still run
    Drain();
  }
  void Stop() override {
    if (sink_->reader.load() != nullptr) {
      dds_set_listener(r_, nullptr);  // waits for a callback in progress
      sink_->reader.store(nullptr);
    }
    if (!thread_.joinable()) return;
    dds_set_guardcondition(stop_, true);
    thread_.join();
  }

 private:
  void Loop() {
    for (;;) {
      dds_attach_t triggered[2];
      const dds_return_t n = dds_waitset_wait(ws_, triggered, 2, DDS_MSECS(200));
      bool stop = false;
      for (dds_return_t i = 0; i < n; ++i) stop |= triggered[i] == 1;
      if (stop) return;
      Drain();
    }
  }
  void Drain() {
    for (;;) {
      struct ddsi_serdata* sd[16];
      dds_sample_info_t info[16];
      const dds_return_t n = dds_takecdr(r_, sd, 16, info, DDS_ANY_STATE);
      if (n <= 0) return;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) {
          ddsi_serdata_unref(sd[i]);
          continue;
        }
        Received m;
        m.wire_bytes = ddsi_serdata_size(sd[i]);
        if (variable_) {
          if (Variable(sd[i], &m)) fn_(std::move(m));
          continue;
        }
        const EnvelopeView* env = InPlace(sd[i], &m.hold);
        // A malformed envelope (offset and size outside its data) is dropped, never read.
        if (env != nullptr && EnvelopeMessage(reinterpret_cast<const uint8_t*>(env),
                                              kHeader + kSizeClasses[cls_], &m.data, &m.size))
          fn_(std::move(m));
      }
    }
  }
  // The envelope of a taken sample where it lies, and in `hold` what keeps it there (the sample's
  // reference, which `sd` hands over). In shared memory that is the iceoryx chunk the writer built
  // the message in; over the network, the received sample's serialized bytes: a fixed-size
  // envelope of octets is its own CDR after the 4-byte encapsulation header, when little endian.
  const EnvelopeView* InPlace(struct ddsi_serdata* sd, std::shared_ptr<const void>* hold) {
    if (sd->iox_chunk != nullptr) {
      *hold = std::shared_ptr<const void>(sd, [](const void* p) {
        ddsi_serdata_unref(static_cast<ddsi_serdata*>(const_cast<void*>(p)));
      });
      return static_cast<const EnvelopeView*>(sd->iox_chunk);
    }
    const size_t need = kCdrHeader + kHeader + kSizeClasses[cls_];
    if (ddsi_serdata_size(sd) >= need) {
      auto ref = std::make_shared<SerRef>();
      ref->sd = ddsi_serdata_to_ser_ref(sd, 0, need, &ref->iov);
      const auto* cdr = static_cast<const uint8_t*>(ref->iov.iov_base);
      ddsi_serdata_unref(sd);  // `ref` holds its own reference
      if (ref->sd != nullptr && ref->iov.iov_len >= need && (cdr[1] & 1) == 1 /* little endian */) {
        *hold = ref;
        return reinterpret_cast<const EnvelopeView*>(cdr + kCdrHeader);
      }
      return nullptr;
    }
    // Anything else is deserialized into a sample of its own.
    auto sample = std::make_shared<std::vector<uint8_t>>(kSampleSizes[cls_]);
    const bool ok = ddsi_serdata_to_sample(sd, sample->data(), nullptr, nullptr);
    ddsi_serdata_unref(sd);
    if (!ok) return nullptr;
    *hold = sample;
    return reinterpret_cast<const EnvelopeView*>(sample->data());
  }
  // The message of a variable-size envelope, read in the received sample's serialized bytes (the
  // CDR's length and bytes; copied only when they do not start 8-aligned). A sample whose bytes
  // cannot be had, or do not hold a whole envelope, is dropped.
  bool Variable(struct ddsi_serdata* sd, Received* m) {
    const size_t bytes = ddsi_serdata_size(sd);
    auto ref = std::make_shared<SerRef>();
    ref->sd = ddsi_serdata_to_ser_ref(sd, 0, bytes, &ref->iov);
    ddsi_serdata_unref(sd);  // `ref` holds its own reference
    if (ref->sd == nullptr || ref->iov.iov_len < bytes) return false;
    const auto* cdr = static_cast<const uint8_t*>(ref->iov.iov_base);
    if (!VariableEnvelopeMessage(cdr, bytes, kSizeClasses[cls_], &m->data, &m->size)) return false;
    if (reinterpret_cast<uintptr_t>(m->data) % 8 != 0) {  // flatbuffers reads in place: aligned
      auto copy = std::make_shared<std::vector<uint64_t>>((m->size + 7) / 8);
      std::memcpy(copy->data(), m->data, m->size);
      m->data = reinterpret_cast<const uint8_t*>(copy->data());
      m->hold = copy;
      return true;
    }
    m->hold = ref;
    return true;
  }
  struct SerRef {
    struct ddsi_serdata* sd = nullptr;
    ddsrt_iovec_t iov{};
    SerRef() = default;
    SerRef(const SerRef&) = delete;
    SerRef& operator=(const SerRef&) = delete;
    ~SerRef() {
      if (sd != nullptr) ddsi_serdata_to_ser_unref(sd, &iov);
    }
  };
  static constexpr size_t kCdrHeader = 4;

  dds_entity_t r_, ws_ = 0, cond_ = 0, stop_ = 0;
  int cls_;
  bool variable_;
  std::function<void(Received)> fn_;
  std::mutex drain_mu_;
  bool zero_copy_ = false;
  std::unique_ptr<ReaderListener> sink_;  // outlives the reader entity (deleted in the destructor)
  std::thread thread_;
};

void ReaderListener::OnData(dds_entity_t, void* arg) {
  auto* self = static_cast<ReaderListener*>(arg);
  if (DdsReader* r = self->reader.load()) r->DrainNow();
}

class DdsParticipant final : public Participant {
 public:
  DdsParticipant(dds_entity_t p, dds_entity_t domain, std::string system, bool shm,
                 std::vector<size_t> pools, std::string pools_source)
      : p_(p),
        domain_(domain),
        system_(std::move(system)),
        shm_(shm),
        pools_(std::move(pools)),
        pools_source_(std::move(pools_source)) {}
  ~DdsParticipant() override {
    dds_delete(p_);
    // The domain too, when this participant made it: it holds the process's registration with
    // RouDi, which otherwise waits for this process to go before it can stop.
    if (domain_ > 0) dds_delete(domain_);
  }
  bool shared_memory() const override { return shm_; }

  Status CreateWriter(const std::string& topic, size_t max_bytes, std::unique_ptr<Writer>* out,
                      const TopicQos& qos, std::string* warning, bool variable_size) override {
    int cls = 0;
    dds_entity_t t = 0;
    DEIXIS_RETURN_IF_ERROR(Topic(topic, max_bytes, qos, &t, &cls, variable_size));
    if (variable_size) {
      dds_qos_t* q = MessageQos(qos, true);
      const dds_entity_t w = dds_create_writer(p_, t, q, nullptr);
      dds_delete_qos(q);
      if (w < 0) return DdsError(fmt::format("creating the writer of {}", topic), w);
      *out = std::make_unique<DdsVariableWriter>(w, cls, topic);
      return OkStatus();
    }
    const bool network_only = !PoolsHold(topic, cls, qos, warning);
    dds_qos_t* q = MessageQos(qos, network_only);
    const dds_entity_t w = dds_create_writer(p_, t, q, nullptr);
    dds_delete_qos(q);
    if (w < 0) return DdsError(fmt::format("creating the writer of {}", topic), w);
    *out = std::make_unique<DdsWriter>(w, cls, topic);
    return OkStatus();
  }
  Status CreateReader(const std::string& topic, size_t max_bytes, std::function<void(Received)> fn,
                      std::unique_ptr<Reader>* out, std::function<void(bool)> on_liveliness,
                      const TopicQos& qos, bool inline_delivery, bool variable_size) override {
    int cls = 0;
    dds_entity_t t = 0;
    DEIXIS_RETURN_IF_ERROR(Topic(topic, max_bytes, qos, &t, &cls, variable_size));
    // The reader too: a shared-memory reader on this host ignores what a writer here sends it over
    // the network, so both ends of a topic the pools cannot hold take the network path.
    dds_qos_t* q = MessageQos(qos, variable_size || !PoolsHold(topic, cls, qos, nullptr));
    auto sink = std::make_unique<ReaderListener>();
    sink->fn = std::move(on_liveliness);
    dds_listener_t* l = dds_create_listener(sink.get());
    dds_lset_liveliness_changed(l, &ReaderListener::OnChanged);
    if (inline_delivery) dds_lset_data_available(l, &ReaderListener::OnData);
    const dds_entity_t r = dds_create_reader(p_, t, q, l);
    dds_delete_listener(l);
    dds_delete_qos(q);
    if (r < 0) return DdsError(fmt::format("creating the reader of {}", topic), r);
    *out = std::make_unique<DdsReader>(p_, r, cls, std::move(fn), std::move(sink), inline_delivery,
                                       variable_size);
    return OkStatus();
  }

 private:
  // Whether the running RouDi has a pool for the topic's envelope (else a loan would abort the
  // process); true when shared memory is not in use or the QoS keeps the topic off it anyway.
  bool PoolsHold(const std::string& topic, int cls, const TopicQos& qos,
                 std::string* warning) const {
    if (!shm_ || !SharedMemoryCanCarry(qos)) return true;
    const size_t need = kSampleSizes[cls] + kChunkOverhead;
    size_t largest = 0;
    for (size_t p : pools_) largest = std::max(largest, p);
    if (largest >= need) return true;
    if (warning != nullptr)
      *warning = fmt::format(
          "topic {}: a loan of its {} byte envelope needs a {} byte chunk, but the largest memory "
          "pool of the running RouDi ({}) holds {} bytes: over the network path instead",
          topic, kSampleSizes[cls], need, pools_source_, largest);
    return false;
  }
  Status Topic(const std::string& topic, size_t max_bytes, const TopicQos& qos, dds_entity_t* t,
               int* cls, bool variable_size) {
    *cls = SizeClassFor(max_bytes);
    if (*cls < 0)
      return InvalidArgument(
          fmt::format("topic {}: messages of up to {} bytes exceed the largest envelope ({} bytes)",
                      topic, max_bytes, kSizeClasses[3]));
    const std::string name = DdsTopicName(system_, topic, variable_size);
    dds_qos_t* q = MessageQos(qos, variable_size);
    *t = dds_create_topic(p_, variable_size ? &deixis_dds_EnvelopeVar_desc : kDescriptors[*cls],
                          name.c_str(), q, nullptr);
    dds_delete_qos(q);
    if (*t < 0) return DdsError(fmt::format("creating topic {}", name), *t);
    return OkStatus();
  }
  dds_entity_t p_, domain_;
  std::string system_;
  bool shm_;
  std::vector<size_t> pools_;  // payload sizes of the running RouDi's memory pools
  std::string pools_source_;
};

std::mutex g_domains_mu;

}  // namespace

size_t MaxMessageBytes(std::string_view type) {
  const msg::MessageTypeInfo* t = msg::FindMessageType(type);
  return t ? t->max_bytes : 4096;
}

bool EnvelopeMessage(const uint8_t* envelope, size_t bytes, const uint8_t** data, size_t* size) {
  if (bytes < kHeader) return false;
  uint32_t offset = 0, n = 0;
  std::memcpy(&offset, envelope, 4);
  std::memcpy(&n, envelope + 4, 4);
  if (n == 0 || static_cast<uint64_t>(offset) + n > bytes - kHeader) return false;
  // Flatbuffers reads its tables in place: a message must start 4-aligned (the data is 8-aligned;
  // a builder's message ends at the data's end and is a multiple of its alignment long). The
  // fuzzer's find: offset 1 made the verifier itself read misaligned.
  if (offset % 4 != 0) return false;
  *data = envelope + kHeader + offset;
  *size = n;
  return true;
}

std::string DdsTopicName(const std::string& system, const std::string& topic, bool variable_size) {
  // DDS topic names allow letters, digits and underscores: "<system>_<topic with . as _>".
  std::string name = system + (variable_size ? "_udp_" : "_") + topic;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  return name;
}

bool VariableEnvelopeMessage(const uint8_t* cdr, size_t bytes, size_t max_size,
                             const uint8_t** data, size_t* size) {
  // Little-endian CDR, {0x00, 0x01} (XCDR1) or {0x00, 0x07} (XCDR2), two option bytes, then the
  // sequence's uint32 length and its bytes (a final struct of one sequence: alike in both).
  if (bytes < 8 || cdr[0] != 0x00 || (cdr[1] != 0x01 && cdr[1] != 0x07))
    return false;  // XCDR1 or XCDR2
  uint32_t n = 0;
  std::memcpy(&n, cdr + 4, 4);
  if (n == 0 || n > max_size || n > bytes - 8) return false;
  *data = cdr + 8;
  *size = n;
  return true;
}

int SizeClassFor(size_t max_bytes) {
  for (int i = 0; i < 4; ++i)
    if (max_bytes <= kSizeClasses[i]) return i;
  return -1;
}

bool RouDiRunning() {
  // RouDi holds an exclusive lock on this file while it runs (stale files from a crash are not).
  const int fd = ::open("/tmp/iox-unique-roudi.lock", O_RDONLY);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  if (!held) ::flock(fd, LOCK_UN);
  ::close(fd);
  return held;
}

namespace {
// The `size = N` of every [[segment.mempool]] of a RouDi TOML file (empty when it has none).
std::vector<size_t> PoolSizes(const std::string& path) {
  std::vector<size_t> sizes;
  std::ifstream f(path);
  for (std::string line; std::getline(f, line);) {
    const size_t k = line.find_first_not_of(" \t");
    if (k == std::string::npos || line.compare(k, 4, "size") != 0) continue;
    const size_t eq = line.find('=', k);
    if (eq == std::string::npos) continue;
    sizes.push_back(std::strtoull(line.c_str() + eq + 1, nullptr, 10));
  }
  return sizes;
}
// The pid in the "# pid N" line `deixis deploy` adds, if that process is an iox-roudi.
bool WrittenForLiveRouDi(const std::string& path) {
  std::ifstream f(path);
  for (std::string line; std::getline(f, line);) {
    if (line.rfind("# pid ", 0) != 0) continue;
    std::ifstream comm("/proc/" + line.substr(6) + "/comm");
    std::string name;
    std::getline(comm, name);
    return name == "iox-roudi";
  }
  return false;
}
}  // namespace

std::vector<size_t> RouDiPools(const std::string& config, std::string* source) {
  if (!config.empty()) {
    *source = config;
    return PoolSizes(config);
  }
  if (WrittenForLiveRouDi(kDeployedRouDiConfig)) {
    *source = std::string(kDeployedRouDiConfig) + ", written by deixis deploy";
    return PoolSizes(kDeployedRouDiConfig);
  }
  if (std::ifstream("/etc/iceoryx/roudi_config.toml").good()) {
    *source = "/etc/iceoryx/roudi_config.toml";
    return PoolSizes("/etc/iceoryx/roudi_config.toml");
  }
  // iceoryx 2.0's MePooConfig defaults (a RouDi started without any configuration): checked
  // against the size of the payload segment such a RouDi reserves (149 MB).
  *source = "iceoryx's built-in pools";
  return {128, 1024, 16 << 10, 128 << 10, 512 << 10, 1 << 20, 4 << 20};
}

std::string CycloneConfig(const Options& o, bool shared_memory) {
  std::string peers;
  for (const auto& p : o.peers) peers += fmt::format("<Peer address=\"{}\"/>", p);
  return fmt::format(
      "<CycloneDDS><Domain id=\"any\">"
      "<General><Interfaces><NetworkInterface address=\"{}\"/></Interfaces>"
      "<AllowMulticast>{}</AllowMulticast></General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>60</"
      "MaxAutoParticipantIndex>"
      "<Peers>{}</Peers><LeaseDuration>2s</LeaseDuration></Discovery>"
      "<SharedMemory><Enable>{}</Enable><LogLevel>warn</LogLevel></SharedMemory>"
      "</Domain></CycloneDDS>",
      o.address, o.multicast ? "true" : "false", peers, shared_memory ? "true" : "false");
}

std::string OwnGroup() {
  const struct group* g = ::getgrgid(::getegid());
  return g != nullptr && g->gr_name != nullptr ? g->gr_name : "";
}

std::string RouDiConfig(const std::vector<size_t>& payload_classes, int chunks_per_class,
                        const std::string& group) {
  for (char c : group)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return "";
  std::string toml = "[general]\nversion = 1\n\n[[segment]]\n";
  if (!group.empty()) toml += fmt::format("reader = \"{}\"\nwriter = \"{}\"\n", group, group);
  toml += "\n";
  for (size_t p : payload_classes)
    toml += fmt::format("[[segment.mempool]]\nsize = {}\ncount = {}\n\n",
                        (p + kHeader + kChunkOverhead + 63) / 64 * 64, chunks_per_class);
  return toml;
}

namespace {
// Where Debian keeps Cyclone's security plugins (libddsc0debian), else the loader's own search.
std::string SecurityPlugin(const char* name) {
  for (const char* dir :
       {"/usr/lib/x86_64-linux-gnu/libddsc0debian", "/usr/lib/aarch64-linux-gnu/libddsc0debian",
        "/usr/lib/libddsc0debian", "/usr/local/lib"}) {
    const std::string path = fmt::format("{}/lib{}.so", dir, name);
    if (::access(path.c_str(), R_OK) == 0) return path;
  }
  return name;
}
}  // namespace

Status Participant::Create(const Options& o, std::unique_ptr<Participant>* out,
                           std::string* warning) {
  const Security& sec = o.security;
  if (sec.enabled())
    for (const auto& [what, file] : {std::pair{"the CA certificate", &sec.identity_ca},
                                     {"the identity certificate", &sec.identity_certificate},
                                     {"the private key", &sec.private_key},
                                     {"the governance", &sec.governance},
                                     {"the permissions", &sec.permissions}})
      if (::access(file->c_str(), R_OK) != 0)
        return NotFound(fmt::format(
            "DDS Security: {} {} cannot be read ({}); `deixis keys PROFILE --out DIR` makes them",
            what, *file, std::strerror(errno)));
  // With security every topic is authenticated and encrypted on the network path; shared memory
  // (iceoryx) is outside DDS Security and guarded by its segments' file permissions instead.
  const bool shm = o.shared_memory && !sec.enabled() && RouDiRunning();
  if (o.shared_memory && !shm && warning != nullptr)
    *warning = sec.enabled() ? "DDS Security: the DDS topics go over the network path, "
                               "authenticated and encrypted (no shared memory)"
                             : "iceoryx's RouDi is not running: the DDS topics go over the network "
                               "path (no shared memory)";
  dds_entity_t domain = 0;
  {
    std::lock_guard<std::mutex> lk(g_domains_mu);
    const std::string xml = CycloneConfig(o, shm);
    domain = dds_create_domain(o.domain, xml.c_str());
    // Already made in this process (a second participant): it keeps its first configuration.
    if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET)
      return DdsError("creating the domain", domain);
  }
  dds_qos_t* pq = nullptr;
  if (sec.enabled()) {
    pq = dds_create_qos();
    auto file = [](const std::string& f) { return "file:" + f; };
    dds_qset_prop(pq, "dds.sec.auth.library.path", SecurityPlugin("dds_security_auth").c_str());
    dds_qset_prop(pq, "dds.sec.auth.library.init", "init_authentication");
    dds_qset_prop(pq, "dds.sec.auth.library.finalize", "finalize_authentication");
    dds_qset_prop(pq, "dds.sec.auth.identity_ca", file(sec.identity_ca).c_str());
    dds_qset_prop(pq, "dds.sec.auth.identity_certificate", file(sec.identity_certificate).c_str());
    dds_qset_prop(pq, "dds.sec.auth.private_key", file(sec.private_key).c_str());
    dds_qset_prop(pq, "dds.sec.crypto.library.path", SecurityPlugin("dds_security_crypto").c_str());
    dds_qset_prop(pq, "dds.sec.crypto.library.init", "init_crypto");
    dds_qset_prop(pq, "dds.sec.crypto.library.finalize", "finalize_crypto");
    dds_qset_prop(pq, "dds.sec.access.library.path", SecurityPlugin("dds_security_ac").c_str());
    dds_qset_prop(pq, "dds.sec.access.library.init", "init_access_control");
    dds_qset_prop(pq, "dds.sec.access.library.finalize", "finalize_access_control");
    dds_qset_prop(pq, "dds.sec.access.permissions_ca", file(sec.identity_ca).c_str());
    dds_qset_prop(pq, "dds.sec.access.governance", file(sec.governance).c_str());
    dds_qset_prop(pq, "dds.sec.access.permissions", file(sec.permissions).c_str());
  }
  const dds_entity_t p = dds_create_participant(o.domain, pq, nullptr);
  if (pq != nullptr) dds_delete_qos(pq);
  if (p < 0 && sec.enabled())
    return Internal(fmt::format(
        "DDS Security refused this participant ({}): its identity ({}) is not signed by the CA "
        "({}), its key does not match it, or the governance ({}) or permissions ({}) are not "
        "as the CA signed them (a changed file) or do not name this identity",
        dds_strretcode(p), sec.identity_certificate, sec.identity_ca, sec.governance,
        sec.permissions));
  if (p < 0) return DdsError("creating the participant", p);
  std::string source;
  std::vector<size_t> pools = shm ? RouDiPools(o.roudi_config, &source) : std::vector<size_t>{};
  *out = std::make_unique<DdsParticipant>(p, domain > 0 ? domain : 0, o.system, shm,
                                          std::move(pools), std::move(source));
  return OkStatus();
}

}  // namespace deixis::graph::dds
