// Captures in the MCAP format (https://mcap.dev/spec, major version 0), written and read here:
// no MCAP library is packaged for Debian. The writer puts messages in chunks (uncompressed, each
// with its CRC-32 and followed by one message index per channel), flushes each chunk to the file
// as it closes, and ends the file with a summary section (schemas, channels, statistics, chunk
// indexes), summary offsets and the footer; so a reader can seek by time, and a file cut off
// mid-write (power loss) is still readable up to its last whole chunk.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graph/status.h"

namespace deixis::mcap {

struct Schema {
  uint16_t id = 0;
  std::string name, encoding;
  std::vector<uint8_t> data;
};

struct Channel {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;
  std::vector<uint8_t> data;
};

uint32_t Crc32(const uint8_t* data, size_t n, uint32_t crc = 0);

class Writer {
 public:
  // `chunk_bytes`: a chunk closes when it holds this much; `chunk_span_ns`: or spans this long.
  static Status Open(const std::string& path, const std::string& profile,
                     std::unique_ptr<Writer>* out, size_t chunk_bytes = 1 << 20,
                     uint64_t chunk_span_ns = 1'000'000'000);
  ~Writer();
  uint16_t AddSchema(const std::string& name, const std::string& encoding,
                     const std::vector<uint8_t>& data);
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic,
                      const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata = {});
  Status Write(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
               const uint8_t* data, size_t size);
  // Writes the summary and the footer; without it the file is readable up to its last chunk.
  Status Close();
  uint64_t messages() const { return message_count_; }

 private:
  Writer() = default;
  Status FlushChunk();
  Status Put(const std::vector<uint8_t>& bytes);
  std::string path_;
  FILE* f_ = nullptr;
  uint64_t offset_ = 0;
  size_t chunk_bytes_ = 0;
  uint64_t chunk_span_ns_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  // The open chunk.
  std::vector<uint8_t> chunk_;
  uint64_t chunk_start_ = UINT64_MAX, chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>>
      chunk_index_;  // channel -> (log time, offset)
  struct ChunkIndex {
    uint64_t start, end, offset, length, index_length, size;
    std::map<uint16_t, uint64_t> index_offsets;
  };
  std::vector<ChunkIndex> chunks_;
  uint64_t message_count_ = 0, first_time_ = UINT64_MAX, last_time_ = 0;
  std::map<uint16_t, uint64_t> per_channel_;
  bool closed_ = false;
  Status error_;
};

class Reader {
 public:
  // A clear error names the file and the offset of what is wrong.
  static Status Open(const std::string& path, std::unique_ptr<Reader>* out);
  const std::vector<Schema>& schemas() const { return schemas_; }
  const std::vector<Channel>& channels() const { return channels_; }
  const Channel* FindChannel(const std::string& topic) const;
  const Schema* FindSchema(uint16_t id) const;
  // True when the file has no (valid) summary and footer: it was read record by record, up to its
  // last whole record; `note()` says where it ends.
  bool truncated() const { return truncated_; }
  const std::string& note() const { return note_; }
  // Every message, in log-time order (ties in file order).
  const std::vector<Message>& messages() const { return messages_; }
  // The messages with start_ns <= log_time < end_ns, reading only the chunks that hold them (by
  // the summary's chunk indexes when there is one).
  Status ReadRange(uint64_t start_ns, uint64_t end_ns, std::vector<Message>* out) const;
  uint64_t chunks() const { return chunk_count_; }

 private:
  Reader() = default;
  Status Parse();
  std::string path_;
  std::vector<uint8_t> bytes_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<Message> messages_;
  struct ChunkRef {
    uint64_t start, end, offset;
  };
  std::vector<ChunkRef> chunk_refs_;
  uint64_t chunk_count_ = 0;
  bool truncated_ = false;
  std::string note_;
};

}  // namespace deixis::mcap
