// Messages between processes and hosts over Cyclone DDS (Debian's 0.10.2, C API), wrapped once
// here: the only place that includes DDS headers. On one host, when iceoryx's RouDi runs, a
// writer loans a fixed-size sample from shared memory, the flatbuffer is built straight into it,
// and a reader reads it in place (dds_takecdr and the serdata's iceoryx chunk); otherwise, and
// between hosts, the same topics go over UDP. Every participant gets an explicit Cyclone
// configuration (interface, unicast peers, multicast off by default), never the machine's default
// interface by accident; systems are kept apart by a topic-name prefix, not by partitions (which
// Cyclone 0.10.2 ignores on the shared-memory path).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "graph/qos.h"
#include "graph/status.h"

namespace deixis::graph::dds {

// The envelopes' payload sizes (messages/envelope.idl). A topic uses the smallest that holds its
// largest message; a message larger than its topic's class is refused with the sizes.
inline constexpr size_t kSizeClasses[] = {4096, 65536, 524288, 2097152};
// What shared memory can carry: volatile, keep-last of depth <= 16 (iceoryx's history).
inline bool SharedMemoryCanCarry(const TopicQos& q) { return !q.transient_local && q.depth <= 16; }
int SizeClassFor(size_t max_bytes);  // index into kSizeClasses, or -1 when none is large enough

// The message inside a received envelope, {uint32 offset; uint32 size; octet data[]} as it lies in
// `bytes` bytes (the writer's host order: little endian on every host deixis runs on): false for a
// malformed one (no message, offset and size outside its data, or a message that does not start
// 4-aligned), which is dropped, never read.
bool EnvelopeMessage(const uint8_t* envelope, size_t bytes, const uint8_t** data, size_t* size);
// The message inside a received variable-size envelope (EnvelopeVar, between hosts) as its
// serialized CDR lies in `bytes` bytes: false for a malformed one (not little-endian CDR, a length
// beyond the bytes or above `max_size`, or an empty message).
bool VariableEnvelopeMessage(const uint8_t* cdr, size_t bytes, size_t max_size,
                             const uint8_t** data, size_t* size);

// The largest message of a deixis message type that crosses processes (its topic's class), as the
// type declares it (messages/messages.h); 4096 for a name that is no message type.
size_t MaxMessageBytes(std::string_view type);

// iceoryx's RouDi daemon is running on this host (in this mount namespace): it holds its lock.
bool RouDiRunning();

// Where `deixis deploy` writes the configuration of the RouDi it starts (with that RouDi's pid).
inline constexpr const char* kDeployedRouDiConfig = "/tmp/deixis-roudi.toml";
// iceoryx adds this much to every chunk's payload (its chunk header and Cyclone's own header).
inline constexpr size_t kChunkOverhead = 104;

// The payload sizes of the memory pools of the RouDi that runs here, and where they were read:
// `config` when given (a RouDi started with `-c config`), else the file `deixis deploy` wrote for
// the RouDi it started (while that RouDi lives), else /etc/iceoryx/roudi_config.toml (what
// iox-roudi reads without -c), else iceoryx 2.0's built-in pools (128 B ... 4 MiB).
std::vector<size_t> RouDiPools(const std::string& config, std::string* source);

// DDS Security's documents for one participant (files; all empty: no security). With them, Cyclone
// DDS's builtin plugins (Debian's libddsc0debian ships them) authenticate every participant against
// the CA, check each one's signed permissions for every topic it reads or writes, and encrypt.
struct Security {
  std::string identity_ca, identity_certificate, private_key;  // PEM
  std::string governance, permissions;                         // S/MIME, signed by the CA
  bool enabled() const { return !identity_ca.empty(); }
};

// The DDS topic name of a deixis topic: "<system>_<topic>", '.' and anything but letters, digits
// and '_' as '_'; the variable-size envelope of topics between hosts: "<system>_udp_<topic>".
std::string DdsTopicName(const std::string& system, const std::string& topic, bool variable_size);

struct Options {
  uint32_t domain = 0;
  Security security;                  // DDS Security; shared memory is not used with it
  std::string system = "deixis";      // topic names: "<system>/<topic>"
  std::string address = "127.0.0.1";  // the network interface (by address) to use
  std::vector<std::string> peers;     // unicast discovery peers
  bool multicast = false;
  bool shared_memory = true;  // used when RouDi runs
  std::string roudi_config;   // the running RouDi's configuration, when deixis did not start it
};

// The Cyclone DDS XML for `o` (what `deixis deploy --print` shows).
std::string CycloneConfig(const Options& o, bool shared_memory);

// The iceoryx RouDi configuration (TOML) with memory pools for these payload classes: each chunk
// needs payload + 104 bytes (the chunk header and the envelope's offset and size), with headroom.
// Within one host shared memory is guarded by file permissions alone (DDS Security does not
// cover it): the payload segment's reader and writer group is `group` (iceoryx names the segment
// /dev/shm/<group> and gives it mode 0660 and that group's ACL entries; its management segment
// and socket are its user's and group's, 0660). Empty: RouDi's own group, iceoryx's default. A
// name that is not a plain group name is refused (empty string returned).
std::string RouDiConfig(const std::vector<size_t>& payload_classes, int chunks_per_class,
                        const std::string& group = "");
// The name of this process's effective group ("" when it has none).
std::string OwnGroup();

class Writer {
 public:
  virtual ~Writer() = default;
  // Memory for one message of up to `capacity` bytes (the topic's class): in shared memory when
  // the path is zero-copy, else a heap sample. Build the flatbuffer so that it ends at
  // data + capacity (a flatbuffers builder over it does), then Publish its size. Until then the
  // same loan is handed out again. One thread at a time.
  virtual Status Loan(uint8_t** data, size_t* capacity) = 0;
  virtual Status Publish(size_t size) = 0;
  // Copies `size` bytes into a sample and writes it.
  virtual Status Write(const uint8_t* data, size_t size) = 0;
  virtual bool zero_copy() const = 0;  // loans come from shared memory
  // How many readers the writer is matched with now (DDS discovery).
  virtual int MatchedReaders() const = 0;
};

// A message received: its bytes, read in place (in shared memory: the chunk the writer built it
// in; over the network: the received sample's buffer), valid as long as `hold` is: the chunk goes
// back to its pool when the last copy of `hold` is dropped. Drop every `hold` before the reader.
struct Received {
  const uint8_t* data = nullptr;
  size_t size = 0;
  size_t wire_bytes =
      0;  // the sample as serialized (CDR): what went on the wire, or in shared memory
  std::shared_ptr<const void> hold;
};

class Reader {
 public:
  virtual ~Reader() = default;
  // No more callbacks after it returns (the reader's thread is joined); the messages already
  // handed out stay valid until the reader is deleted.
  virtual void Stop() = 0;
  virtual bool zero_copy() const = 0;
};

class Participant {
 public:
  // Shared memory is used only when asked and RouDi runs (creating a shared-memory participant
  // without RouDi blocks for a minute and aborts the process); else the network path, with one
  // warning in `warning`.
  static Status Create(const Options& o, std::unique_ptr<Participant>* out, std::string* warning);
  virtual ~Participant() = default;
  virtual bool shared_memory() const = 0;
  // `qos` of both ends must agree (the profile gives both). A topic that shared memory cannot carry
  // (transient local, or deeper than 16) goes over the network path even on one host.
  // A message of the topic's class larger than every pool of the running RouDi would abort the
  // process when loaned: such a topic goes over the network path, and `warning` says why, with
  // the sizes.
  // `variable_size`: the topic's readers are on other hosts: a sample holds only the message's
  // bytes (EnvelopeVar), over UDP, never shared memory. Both ends must say the same (it is another
  // DDS topic: "<system>_udp_<topic>").
  virtual Status CreateWriter(const std::string& topic, size_t max_bytes,
                              std::unique_ptr<Writer>* out, const TopicQos& qos = TopicQos{},
                              std::string* warning = nullptr, bool variable_size = false) = 0;
  // `on_message` hears each message (see Received). `on_liveliness`
  // (optional) hears when the topic's last writer is lost (DDS liveliness: its process died or the
  // link is cut; within the 2 s lease) and when a writer is back.
  // `inline_delivery`: `on_message` runs on DDS's own delivering thread (iceoryx's listener in
  // shared memory, the receive thread over UDP) as the sample arrives: one thread wake-up less
  // (measured: bench/transport_bench). It must then never block; otherwise the reader has a thread
  // of its own, woken by a waitset, that may.
  virtual Status CreateReader(const std::string& topic, size_t max_bytes,
                              std::function<void(Received)> on_message,
                              std::unique_ptr<Reader>* out,
                              std::function<void(bool alive)> on_liveliness = nullptr,
                              const TopicQos& qos = TopicQos{}, bool inline_delivery = false,
                              bool variable_size = false) = 0;
};

}  // namespace deixis::graph::dds
