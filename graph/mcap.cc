#include "graph/mcap.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>

namespace deixis::mcap {

namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0a,
  kStatistics = 0x0b,
  kMetadata = 0x0c,
  kMetadataIndex = 0x0d,
  kSummaryOffset = 0x0e,
  kDataEnd = 0x0f,
};

// Little-endian builders.
struct Out {
  std::vector<uint8_t> b;
  void u8(uint8_t v) { b.push_back(v); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void bytes(const uint8_t* p, size_t n) { b.insert(b.end(), p, p + n); }
  // A u32 byte length, then the bytes (MCAP's maps and arrays).
  void prefixed(const Out& inner) {
    u32(static_cast<uint32_t>(inner.b.size()));
    bytes(inner.b.data(), inner.b.size());
  }
};

// A record: opcode, u64 length, body.
std::vector<uint8_t> Record(uint8_t op, const std::vector<uint8_t>& body) {
  Out o;
  o.u8(op);
  o.u64(body.size());
  o.bytes(body.data(), body.size());
  return o.b;
}

std::vector<uint8_t> SchemaBody(const Schema& s) {
  Out o;
  o.u16(s.id);
  o.str(s.name);
  o.str(s.encoding);
  o.u32(static_cast<uint32_t>(s.data.size()));
  o.bytes(s.data.data(), s.data.size());
  return o.b;
}

std::vector<uint8_t> ChannelBody(const Channel& c) {
  Out o;
  o.u16(c.id);
  o.u16(c.schema_id);
  o.str(c.topic);
  o.str(c.message_encoding);
  Out m;
  for (const auto& [k, v] : c.metadata) {
    m.str(k);
    m.str(v);
  }
  o.prefixed(m);
  return o.b;
}

}  // namespace

uint32_t Crc32(const uint8_t* data, size_t n, uint32_t crc) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

// ---- Writer -----------------------------------------------------------------------------------

Status Writer::Open(const std::string& path, const std::string& profile,
                    std::unique_ptr<Writer>* out, size_t chunk_bytes, uint64_t chunk_span_ns) {
  auto w = std::unique_ptr<Writer>(new Writer());
  w->path_ = path;
  w->chunk_bytes_ = chunk_bytes;
  w->chunk_span_ns_ = chunk_span_ns;
  w->f_ = std::fopen(path.c_str(), "wb");
  if (w->f_ == nullptr)
    return NotFound(fmt::format("{}: cannot create the capture: {}", path, std::strerror(errno)));
  DEIXIS_RETURN_IF_ERROR(w->Put(std::vector<uint8_t>(kMagic, kMagic + 8)));
  Out h;
  h.str(profile);
  h.str("deixis");
  DEIXIS_RETURN_IF_ERROR(w->Put(Record(kHeader, h.b)));
  *out = std::move(w);
  return OkStatus();
}

Writer::~Writer() {
  if (!closed_) (void)Close();
}

Status Writer::Put(const std::vector<uint8_t>& bytes) {
  if (!error_.ok()) return error_;
  if (f_ == nullptr) return error_ = DataLoss(fmt::format("{}: the capture is not open", path_));
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size())
    error_ = DataLoss(
        fmt::format("{}: write failed at offset {}: {}", path_, offset_, std::strerror(errno)));
  offset_ += bytes.size();
  return error_;
}

uint16_t Writer::AddSchema(const std::string& name, const std::string& encoding,
                           const std::vector<uint8_t>& data) {
  for (const auto& s : schemas_)
    if (s.name == name && s.encoding == encoding) return s.id;
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  schemas_.push_back(s);
  (void)Put(Record(kSchema, SchemaBody(s)));  // before any chunk that uses it
  return s.id;
}

uint16_t Writer::AddChannel(uint16_t schema_id, const std::string& topic,
                            const std::string& encoding,
                            const std::map<std::string, std::string>& metadata) {
  for (const auto& c : channels_)
    if (c.topic == topic) return c.id;
  Channel c{static_cast<uint16_t>(channels_.size() + 1), schema_id, topic, encoding, metadata};
  channels_.push_back(c);
  (void)Put(Record(kChannel, ChannelBody(c)));
  return c.id;
}

Status Writer::Write(uint16_t channel, uint32_t seq, uint64_t log_time, uint64_t publish_time,
                     const uint8_t* data, size_t size) {
  if (closed_) return FailedPrecondition(fmt::format("{}: capture already closed", path_));
  if (!chunk_.empty() && (chunk_.size() >= chunk_bytes_ ||
                          (log_time > chunk_start_ && log_time - chunk_start_ >= chunk_span_ns_)))
    DEIXIS_RETURN_IF_ERROR(FlushChunk());
  Out m;
  m.u16(channel);
  m.u32(seq);
  m.u64(log_time);
  m.u64(publish_time);
  m.bytes(data, size);
  chunk_index_[channel].push_back({log_time, chunk_.size()});
  const auto rec = Record(kMessage, m.b);
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  ++message_count_;
  ++per_channel_[channel];
  return error_;
}

Status Writer::FlushChunk() {
  if (chunk_.empty()) return OkStatus();
  Out c;
  c.u64(chunk_start_);
  c.u64(chunk_end_);
  c.u64(chunk_.size());
  c.u32(Crc32(chunk_.data(), chunk_.size()));
  c.str("");  // uncompressed
  c.u64(chunk_.size());
  c.bytes(chunk_.data(), chunk_.size());
  ChunkIndex ci{chunk_start_, chunk_end_, offset_, 0, 0, chunk_.size(), {}};
  const auto rec = Record(kChunk, c.b);
  ci.length = rec.size();
  DEIXIS_RETURN_IF_ERROR(Put(rec));
  const uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Out mi;
    mi.u16(channel);
    mi.u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      mi.u64(t);
      mi.u64(off);
    }
    ci.index_offsets[channel] = offset_;
    DEIXIS_RETURN_IF_ERROR(Put(Record(kMessageIndex, mi.b)));
  }
  ci.index_length = offset_ - index_start;
  chunks_.push_back(ci);
  chunk_.clear();
  chunk_index_.clear();
  chunk_start_ = UINT64_MAX;
  chunk_end_ = 0;
  // A whole chunk reaches the disk's cache before the next begins: a cut-off file keeps it.
  if (std::fflush(f_) != 0)
    error_ = DataLoss(fmt::format("{}: flush failed: {}", path_, std::strerror(errno)));
  return error_;
}

Status Writer::Close() {
  if (closed_) return error_;
  closed_ = true;
  if (f_ == nullptr) return error_;  // the open failed: nothing to finish
  (void)FlushChunk();
  Out de;
  de.u32(0);  // no CRC of the data section (chunks carry their own)
  (void)Put(Record(kDataEnd, de.b));
  const uint64_t summary_start = offset_;
  std::vector<uint8_t> summary;
  struct Group {
    uint8_t op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](uint8_t op, const std::vector<std::vector<uint8_t>>& recs) {
    if (recs.empty()) return;
    Group g{op, summary_start + summary.size(), 0};
    for (const auto& r : recs) summary.insert(summary.end(), r.begin(), r.end());
    g.length = summary_start + summary.size() - g.start;
    groups.push_back(g);
  };
  std::vector<std::vector<uint8_t>> recs;
  for (const auto& s : schemas_) recs.push_back(Record(kSchema, SchemaBody(s)));
  group(kSchema, recs);
  recs.clear();
  for (const auto& c : channels_) recs.push_back(Record(kChannel, ChannelBody(c)));
  group(kChannel, recs);
  Out st;
  st.u64(message_count_);
  st.u16(static_cast<uint16_t>(schemas_.size()));
  st.u32(static_cast<uint32_t>(channels_.size()));
  st.u32(0);  // attachments
  st.u32(0);  // metadata
  st.u32(static_cast<uint32_t>(chunks_.size()));
  st.u64(message_count_ ? first_time_ : 0);
  st.u64(message_count_ ? last_time_ : 0);
  Out counts;
  for (const auto& [ch, n] : per_channel_) {
    counts.u16(ch);
    counts.u64(n);
  }
  st.prefixed(counts);
  group(kStatistics, {Record(kStatistics, st.b)});
  recs.clear();
  for (const auto& ci : chunks_) {
    Out o;
    o.u64(ci.start);
    o.u64(ci.end);
    o.u64(ci.offset);
    o.u64(ci.length);
    Out offs;
    for (const auto& [ch, off] : ci.index_offsets) {
      offs.u16(ch);
      offs.u64(off);
    }
    o.prefixed(offs);
    o.u64(ci.index_length);
    o.str("");
    o.u64(ci.size);
    o.u64(ci.size);
    recs.push_back(Record(kChunkIndex, o.b));
  }
  group(kChunkIndex, recs);
  const uint64_t offsets_start = summary_start + summary.size();
  for (const auto& g : groups) {
    Out o;
    o.u8(g.op);
    o.u64(g.start);
    o.u64(g.length);
    const auto r = Record(kSummaryOffset, o.b);
    summary.insert(summary.end(), r.begin(), r.end());
  }
  // The footer's CRC covers the summary, the summary offsets and the footer up to the CRC itself.
  std::vector<uint8_t> footer_rec = Record(kFooter, [&] {
    Out b;
    b.u64(summary_start);
    b.u64(offsets_start);
    b.u32(0);
    return b.b;
  }());
  std::vector<uint8_t> crc_input = summary;
  crc_input.insert(crc_input.end(), footer_rec.begin(), footer_rec.end() - 4);
  const uint32_t crc = Crc32(crc_input.data(), crc_input.size());
  for (int i = 0; i < 4; ++i)
    footer_rec[footer_rec.size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
  (void)Put(summary);
  (void)Put(footer_rec);
  (void)Put(std::vector<uint8_t>(kMagic, kMagic + 8));
  if (std::fclose(f_) != 0 && error_.ok())
    error_ = DataLoss(fmt::format("{}: close failed", path_));
  f_ = nullptr;
  return error_;
}

// ---- Reader -----------------------------------------------------------------------------------

namespace {

// A bounds-checked little-endian cursor over [p, end); `base` is the file offset of p.
struct In {
  const uint8_t* p;
  const uint8_t* end;
  uint64_t base;
  const uint8_t* start;
  bool ok = true;
  In(const uint8_t* b, size_t n, uint64_t file_offset)
      : p(b), end(b + n), base(file_offset), start(b) {}
  uint64_t offset() const { return base + static_cast<uint64_t>(p - start); }
  bool need(size_t n) {
    if (static_cast<size_t>(end - p) < n) ok = false;
    return ok;
  }
  uint64_t le(int n) {
    if (!need(n)) return 0;
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
    p += n;
    return v;
  }
  uint8_t u8() { return static_cast<uint8_t>(le(1)); }
  uint16_t u16() { return static_cast<uint16_t>(le(2)); }
  uint32_t u32() { return static_cast<uint32_t>(le(4)); }
  uint64_t u64() { return le(8); }
  std::string str() {
    const uint32_t n = u32();
    if (!need(n)) return {};
    std::string s(reinterpret_cast<const char*>(p), n);
    p += n;
    return s;
  }
  std::vector<uint8_t> bytes(uint64_t n) {
    if (!need(n)) return {};
    std::vector<uint8_t> v(p, p + n);
    p += n;
    return v;
  }
};

}  // namespace

const Channel* Reader::FindChannel(const std::string& topic) const {
  for (const auto& c : channels_)
    if (c.topic == topic) return &c;
  return nullptr;
}

const Schema* Reader::FindSchema(uint16_t id) const {
  for (const auto& s : schemas_)
    if (s.id == id) return &s;
  return nullptr;
}

Status Reader::Open(const std::string& path, std::unique_ptr<Reader>* out) {
  auto r = std::unique_ptr<Reader>(new Reader());
  r->path_ = path;
  std::ifstream f(path, std::ios::binary);
  if (!f) return NotFound(fmt::format("{}: cannot open the capture", path));
  r->bytes_.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  DEIXIS_RETURN_IF_ERROR(r->Parse());
  *out = std::move(r);
  return OkStatus();
}

Status Reader::Parse() {
  const size_t n = bytes_.size();
  if (n < 8 || std::memcmp(bytes_.data(), kMagic, 8) != 0)
    return DataLoss(fmt::format("{}: offset 0: not an MCAP file (bad magic)", path_));
  // Is the end intact (footer + magic)? Then the file was closed; else read up to the last whole
  // record.
  const bool closed = n >= 8 + 9 + 20 + 8 && std::memcmp(bytes_.data() + n - 8, kMagic, 8) == 0 &&
                      bytes_[n - 8 - 29] == kFooter;
  truncated_ = !closed;
  auto add_schema = [&](In& b) {
    Schema s;
    s.id = b.u16();
    s.name = b.str();
    s.encoding = b.str();
    s.data = b.bytes(b.u32());
    if (b.ok && !FindSchema(s.id)) schemas_.push_back(std::move(s));
  };
  auto add_channel = [&](In& b) {
    Channel c;
    c.id = b.u16();
    c.schema_id = b.u16();
    c.topic = b.str();
    c.message_encoding = b.str();
    const uint32_t len = b.u32();
    if (!b.need(len)) return;
    In m(b.p, len, b.offset());
    while (m.ok && m.p < m.end) {
      std::string k = m.str(), v = m.str();
      if (m.ok) c.metadata[k] = v;
    }
    b.p += len;
    if (b.ok && !FindChannel(c.topic)) channels_.push_back(std::move(c));
  };
  auto add_message = [&](In& b, size_t len) {
    Message m;
    m.channel_id = b.u16();
    m.sequence = b.u32();
    m.log_time = b.u64();
    m.publish_time = b.u64();
    if (!b.ok || len < 22) return false;
    m.data = b.bytes(len - 22);
    messages_.push_back(std::move(m));
    return b.ok;
  };
  In top(bytes_.data() + 8, n - 8, 8);
  bool data_end = false;
  while (top.p < top.end && !data_end) {
    const uint64_t at = top.offset();
    if (static_cast<size_t>(top.end - top.p) < 9) {
      note_ = fmt::format("ends inside a record header at offset {}", at);
      truncated_ = true;
      break;
    }
    const uint8_t op = top.u8();
    const uint64_t len = top.u64();
    if (static_cast<uint64_t>(top.end - top.p) < len) {
      if (closed)
        return DataLoss(
            fmt::format("{}: offset {}: record 0x{:02x} of {} bytes runs past the end of the file",
                        path_, at, op, len));
      note_ = fmt::format("cut off in a record at offset {} (0x{:02x}, {} of {} bytes)", at, op,
                          top.end - top.p, len);
      truncated_ = true;
      break;
    }
    In body(top.p, len, top.offset());
    top.p += len;
    switch (op) {
      case kHeader:
      case kMessageIndex:
      case kAttachment:
      case kMetadata:
        break;
      case kSchema:
        add_schema(body);
        break;
      case kChannel:
        add_channel(body);
        break;
      case kMessage:
        if (!add_message(body, len))
          return DataLoss(fmt::format("{}: offset {}: malformed message record", path_, at));
        break;
      case kChunk: {
        ChunkRef ref{body.u64(), body.u64(), at};
        const uint64_t usize = body.u64();
        const uint32_t crc = body.u32();
        const std::string compression = body.str();
        const uint64_t rlen = body.u64();
        if (!body.ok || !body.need(rlen))
          return DataLoss(fmt::format("{}: offset {}: malformed chunk header", path_, at));
        if (!compression.empty())
          return FailedPrecondition(fmt::format(
              "{}: offset {}: chunk compressed with '{}' (only uncompressed chunks are read)",
              path_, at, compression));
        if (usize != rlen || (crc != 0 && Crc32(body.p, rlen) != crc))
          return DataLoss(
              fmt::format("{}: offset {}: chunk CRC mismatch (the capture is corrupt)", path_, at));
        In recs(body.p, rlen, body.offset());
        while (recs.p < recs.end) {
          const uint64_t rat = recs.offset();
          const uint8_t rop = recs.u8();
          const uint64_t rl = recs.u64();
          if (!recs.ok || !recs.need(rl))
            return DataLoss(fmt::format("{}: offset {}: malformed record in a chunk", path_, rat));
          In rb(recs.p, rl, recs.offset());
          recs.p += rl;
          if (rop == kSchema)
            add_schema(rb);
          else if (rop == kChannel)
            add_channel(rb);
          else if (rop == kMessage && !add_message(rb, rl))
            return DataLoss(fmt::format("{}: offset {}: malformed message record", path_, rat));
        }
        chunk_refs_.push_back(ref);
        ++chunk_count_;
        break;
      }
      case kDataEnd:
        data_end = true;
        break;
      case kFooter:
        data_end = true;
        break;
      default:
        if (op == 0 || op > 0x14)
          return DataLoss(
              fmt::format("{}: offset {}: unknown record type 0x{:02x}", path_, at, op));
        break;  // summary records and newer ones: skipped
    }
  }
  if (closed) {
    // Check the summary's CRC when the footer has one.
    In foot(bytes_.data() + n - 8 - 20, 20, n - 28);
    const uint64_t summary_start = foot.u64();
    foot.u64();
    const uint32_t crc = foot.u32();
    if (summary_start > 0 && crc != 0) {
      if (summary_start >= n)
        return DataLoss(fmt::format("{}: offset {}: footer points past the end", path_, n - 28));
      const uint32_t got = Crc32(bytes_.data() + summary_start, n - 8 - 4 - summary_start);
      if (got != crc)
        return DataLoss(fmt::format("{}: offset {}: summary CRC mismatch (the capture is corrupt)",
                                    path_, summary_start));
    }
    // What the summary says against what was read: a damaged record in the data section (a
    // message index of length 0 makes the following bytes read as records, one of which may end
    // the data) would otherwise stop the reading early and report a complete capture.
    if (summary_start > 0 && summary_start < n - 8 - 29) {
      In sum(bytes_.data() + summary_start, n - 8 - 29 - summary_start, summary_start);
      bool have_stats = false;
      uint64_t stat_messages = 0, stat_chunks = 0, chunk_indexes = 0;
      while (sum.ok && static_cast<size_t>(sum.end - sum.p) >= 9) {
        const uint8_t op = sum.u8();
        const uint64_t len = sum.u64();
        if (!sum.need(len)) break;
        In b(sum.p, len, sum.offset());
        sum.p += len;
        if (op == kStatistics) {
          stat_messages = b.u64();
          b.u16();
          b.u32();
          b.u32();
          b.u32();
          stat_chunks = b.u32();
          have_stats = b.ok;
        } else if (op == kChunkIndex) {
          ++chunk_indexes;
        }
      }
      if (have_stats && (stat_messages != messages_.size() || stat_chunks != chunk_count_))
        return DataLoss(fmt::format(
            "{}: the summary counts {} messages in {} chunks, the data section gave {} in {} "
            "(a damaged record cut the reading short: the capture is corrupt)",
            path_, stat_messages, stat_chunks, messages_.size(), chunk_count_));
      if (chunk_indexes > 0 && chunk_indexes != chunk_count_)
        return DataLoss(fmt::format(
            "{}: the summary indexes {} chunks, the data section has {} (the capture is corrupt)",
            path_, chunk_indexes, chunk_count_));
    }
  } else if (note_.empty()) {
    note_ = fmt::format("no footer: read up to offset {}", top.offset());
  }
  std::stable_sort(messages_.begin(), messages_.end(),
                   [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
  return OkStatus();
}

Status Reader::ReadRange(uint64_t start_ns, uint64_t end_ns, std::vector<Message>* out) const {
  out->clear();
  // Only the chunks whose span meets the range are looked at (their offsets are known).
  for (const auto& c : chunk_refs_) {
    if (c.end < start_ns || c.start >= end_ns) continue;
    In top(bytes_.data() + c.offset, bytes_.size() - c.offset, c.offset);
    top.u8();
    const uint64_t len = top.u64();
    In body(top.p, len, top.offset());
    body.u64();
    body.u64();
    body.u64();
    body.u32();
    body.str();
    const uint64_t rlen = body.u64();
    In recs(body.p, rlen, body.offset());
    while (recs.ok && recs.p < recs.end) {
      const uint8_t op = recs.u8();
      const uint64_t rl = recs.u64();
      if (!recs.need(rl)) break;
      In rb(recs.p, rl, recs.offset());
      recs.p += rl;
      if (op != kMessage) continue;
      Message m;
      m.channel_id = rb.u16();
      m.sequence = rb.u32();
      m.log_time = rb.u64();
      m.publish_time = rb.u64();
      m.data = rb.bytes(rl - 22);
      if (m.log_time >= start_ns && m.log_time < end_ns) out->push_back(std::move(m));
    }
  }
  std::stable_sort(out->begin(), out->end(),
                   [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
  return OkStatus();
}

}  // namespace deixis::mcap
