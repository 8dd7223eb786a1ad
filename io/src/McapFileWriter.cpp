#include "McapFileWriter.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "ChunkCodec.hpp"

namespace tread {

namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
constexpr uint8_t kOpHeader = 0x01, kOpFooter = 0x02, kOpSchema = 0x03, kOpChannel = 0x04, kOpMessage = 0x05,
                  kOpChunk = 0x06, kOpMessageIndex = 0x07, kOpChunkIndex = 0x08, kOpStatistics = 0x0B,
                  kOpSummaryOffset = 0x0E, kOpDataEnd = 0x0F;
// rosbag2's mcap storage default chunk size (uncompressed bytes before a chunk is closed).
constexpr size_t kChunkBytes = 768 * 1024;

/// Little-endian serialization of MCAP record fields.
struct Bytes {
  std::vector<uint8_t> b;
  template <typename T>
  Bytes& put(T v) {
    const size_t at = b.size();
    b.resize(at + sizeof(T));
    std::memcpy(b.data() + at, &v, sizeof(T));
    return *this;
  }
  Bytes& str(const std::string& s) {
    put(static_cast<uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
    return *this;
  }
  Bytes& raw(const std::vector<uint8_t>& v) {
    b.insert(b.end(), v.begin(), v.end());
    return *this;
  }
};

std::vector<uint8_t> record(uint8_t op, const std::vector<uint8_t>& content) {
  Bytes r;
  r.put(op).put(static_cast<uint64_t>(content.size())).raw(content);
  return r.b;
}

uint32_t crcOf(uint32_t crc, const uint8_t* p, size_t n) {
  while (n > 0) {
    const size_t k = std::min<size_t>(n, size_t{1} << 30);
    crc = static_cast<uint32_t>(crc32(crc, p, static_cast<uInt>(k)));
    p += k;
    n -= k;
  }
  return crc;
}

}  // namespace

Expected<std::unique_ptr<McapFileWriter>> McapFileWriter::create(const std::string& path,
                                                                 const std::string& compression) {
  const std::string c = compression == "none" ? "" : compression;
  if (c != "" && c != "lz4" && c != "zstd")
    return Status::unsupported("unknown MCAP chunk compression '" + compression + "' (none, lz4, zstd)");
  std::unique_ptr<McapFileWriter> w(new McapFileWriter(path, c));
  w->out_.open(path, std::ios::binary | std::ios::trunc);
  if (!w->out_) return Status::ioError(path + ": cannot create");
  if (Status s = w->emit(std::vector<uint8_t>(kMagic, kMagic + sizeof(kMagic))); !s) return s;
  Bytes header;
  header.str("ros2").str(std::string("tread ") + "mcap writer");
  if (Status s = w->emit(record(kOpHeader, header.b)); !s) return s;
  return w;
}

Status McapFileWriter::emit(const std::vector<uint8_t>& bytes) {
  out_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out_) return Status::ioError(path_ + ": write failed");
  crc_ = crcOf(crc_, bytes.data(), bytes.size());
  pos_ += bytes.size();
  return Status::ok();
}

Status McapFileWriter::addTopic(const BagTopic& t, uint16_t id) {
  uint16_t schema_id = 0;
  if (auto it = schema_of_type_.find(t.type); it != schema_of_type_.end()) {
    schema_id = it->second;
  } else {
    schema_id = static_cast<uint16_t>(schema_of_type_.size() + 1);
    schema_of_type_[t.type] = schema_id;
    Bytes s;
    s.put(schema_id).str(t.type).str(t.definition_encoding.empty() ? "ros2msg" : t.definition_encoding);
    s.str(t.message_definition);
    auto rec = record(kOpSchema, s.b);
    chunk_.insert(chunk_.end(), rec.begin(), rec.end());
    schema_records_.push_back(std::move(s.b));
  }
  Bytes meta;
  meta.str("offered_qos_profiles").str(t.offered_qos_profiles);
  if (!t.type_description_hash.empty()) meta.str("topic_type_hash").str(t.type_description_hash);
  Bytes c;
  c.put(id).put(schema_id).str(t.name).str(t.serialization_format);
  c.put(static_cast<uint32_t>(meta.b.size())).raw(meta.b);
  auto rec = record(kOpChannel, c.b);
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  channel_records_.push_back(std::move(c.b));
  channel_counts_[id] = 0;
  return Status::ok();
}

Status McapFileWriter::write(const BagMessage& msg, uint16_t topic_id) {
  const auto t = static_cast<uint64_t>(msg.log_time_ns);
  Bytes m;
  m.put(topic_id).put(++sequence_[topic_id]).put(t).put(t).raw(msg.data);
  chunk_messages_[topic_id].emplace_back(t, chunk_.size());
  auto rec = record(kOpMessage, m.b);
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  if (!chunk_has_messages_ || t < chunk_start_) chunk_start_ = t;
  if (!chunk_has_messages_ || t > chunk_end_) chunk_end_ = t;
  if (message_count_ == 0 || t < start_) start_ = t;
  if (message_count_ == 0 || t > end_) end_ = t;
  chunk_has_messages_ = true;
  ++message_count_;
  ++channel_counts_[topic_id];
  if (chunk_.size() >= kChunkBytes) return flushChunk();
  return Status::ok();
}

Status McapFileWriter::flushChunk() {
  if (chunk_.empty()) return Status::ok();
  auto packed = compressChunk(chunk_, compression_);
  if (!packed) return packed.status().withContext(path_);
  ChunkIndexEntry idx;
  idx.start = chunk_has_messages_ ? chunk_start_ : 0;
  idx.end = chunk_has_messages_ ? chunk_end_ : 0;
  idx.offset = pos_;
  idx.compressed = packed->size();
  idx.uncompressed = chunk_.size();
  Bytes c;
  c.put(idx.start).put(idx.end).put(static_cast<uint64_t>(chunk_.size()));
  c.put(crcOf(0, chunk_.data(), chunk_.size())).str(compression_);
  c.put(static_cast<uint64_t>(packed->size())).raw(*packed);
  auto rec = record(kOpChunk, c.b);
  idx.length = rec.size();
  if (Status s = emit(rec); !s) return s;
  const uint64_t index_start = pos_;
  for (const auto& [channel, entries] : chunk_messages_) {
    Bytes mi;
    mi.put(channel).put(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) mi.put(time).put(offset);
    idx.index_offsets[channel] = pos_;
    if (Status s = emit(record(kOpMessageIndex, mi.b)); !s) return s;
  }
  idx.index_length = pos_ - index_start;
  chunk_index_.push_back(std::move(idx));
  chunk_.clear();
  chunk_messages_.clear();
  chunk_has_messages_ = false;
  return Status::ok();
}

Status McapFileWriter::finish(const std::string& /*metadata_yaml*/) {
  if (Status s = flushChunk(); !s) return s;
  Bytes data_end;
  data_end.put(crc_);
  if (Status s = emit(record(kOpDataEnd, data_end.b)); !s) return s;

  const uint64_t summary_start = pos_;
  crc_ = 0;
  std::vector<std::pair<uint8_t, std::pair<uint64_t, uint64_t>>> groups;
  auto group = [&](uint8_t op, const std::vector<std::vector<uint8_t>>& contents) -> Status {
    if (contents.empty()) return Status::ok();
    const uint64_t start = pos_;
    for (const auto& c : contents)
      if (Status s = emit(record(op, c)); !s) return s;
    groups.push_back({op, {start, pos_ - start}});
    return Status::ok();
  };
  if (Status s = group(kOpSchema, schema_records_); !s) return s;
  if (Status s = group(kOpChannel, channel_records_); !s) return s;
  Bytes stats;
  stats.put(message_count_).put(static_cast<uint16_t>(schema_records_.size()));
  stats.put(static_cast<uint32_t>(channel_records_.size())).put(uint32_t{0}).put(uint32_t{0});
  stats.put(static_cast<uint32_t>(chunk_index_.size())).put(start_).put(end_);
  stats.put(static_cast<uint32_t>(channel_counts_.size() * 10));
  for (const auto& [id, n] : channel_counts_) stats.put(id).put(n);
  if (Status s = group(kOpStatistics, {stats.b}); !s) return s;
  std::vector<std::vector<uint8_t>> chunk_indexes;
  for (const auto& ci : chunk_index_) {
    Bytes r;
    r.put(ci.start).put(ci.end).put(ci.offset).put(ci.length);
    r.put(static_cast<uint32_t>(ci.index_offsets.size() * 10));
    for (const auto& [id, off] : ci.index_offsets) r.put(id).put(off);
    r.put(ci.index_length).str(compression_).put(ci.compressed).put(ci.uncompressed);
    chunk_indexes.push_back(std::move(r.b));
  }
  if (Status s = group(kOpChunkIndex, chunk_indexes); !s) return s;
  const uint64_t summary_offset_start = pos_;
  for (const auto& [op, range] : groups) {
    Bytes so;
    so.put(op).put(range.first).put(range.second);
    if (Status s = emit(record(kOpSummaryOffset, so.b)); !s) return s;
  }
  // The summary CRC covers the summary start through the footer's summary_offset_start field.
  Bytes footer_head;
  footer_head.put(kOpFooter).put(uint64_t{20}).put(summary_start).put(summary_offset_start);
  if (Status s = emit(footer_head.b); !s) return s;
  Bytes tail;
  tail.put(crc_);
  tail.b.insert(tail.b.end(), kMagic, kMagic + sizeof(kMagic));
  if (Status s = emit(tail.b); !s) return s;
  out_.close();
  if (!out_) return Status::ioError(path_ + ": close failed");
  const int fd = ::open(path_.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    return Status::ioError(path_ + ": cannot fsync");
  }
  ::close(fd);
  return Status::ok();
}

}  // namespace tread
