#include "McapFileReader.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "ByteCursor.hpp"
#include "ChunkCodec.hpp"
#include "tread/core/Limits.hpp"

namespace tread {

namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
constexpr uint64_t kRecordPrefix = 9;  // opcode + uint64 length
constexpr uint64_t kFooterBytes = 20;
// Opcodes from the MCAP specification.
constexpr uint8_t kOpHeader = 0x01, kOpFooter = 0x02, kOpSchema = 0x03, kOpChannel = 0x04, kOpMessage = 0x05,
                  kOpChunk = 0x06, kOpDataEnd = 0x0F;
constexpr uint64_t kMessageFixedBytes = 2 + 4 + 8 + 8;

uint32_t crcOf(uint32_t crc, std::span<const uint8_t> b) {
  // zlib's crc32 takes uInt lengths; feed large ranges in pieces.
  while (!b.empty()) {
    const size_t n = std::min<size_t>(b.size(), size_t{1} << 30);
    crc = static_cast<uint32_t>(crc32(crc, b.data(), static_cast<uInt>(n)));
    b = b.subspan(n);
  }
  return crc;
}

}  // namespace

Expected<std::unique_ptr<McapFileReader>> McapFileReader::open(const std::string& path, Crc crc) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Status::notFound(path + ": no such bag file");
  std::unique_ptr<McapFileReader> r(new McapFileReader(path));
  r->check_crc_ = crc == Crc::Check;
  r->file_size_ = std::filesystem::file_size(path, ec);
  r->in_.open(path, std::ios::binary);
  if (ec || !r->in_) return Status::ioError(path + ": cannot open for reading");
  if (Status s = r->scan(); !s) return s;
  return r;
}

Status McapFileReader::fail(uint64_t offset, const std::string& what) const {
  return Status::badInput(path_ + ": MCAP " + what + " (at byte " + std::to_string(offset) + " of " +
                          std::to_string(file_size_) + ")");
}

Status McapFileReader::readAt(uint64_t offset, uint64_t size, std::vector<uint8_t>& out) {
  if (offset > file_size_ || size > file_size_ - offset)
    return fail(offset, "record runs past the end of the file");
  out.resize(static_cast<size_t>(size));
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(size));
  if (!in_) return Status::ioError(path_ + ": read failed at byte " + std::to_string(offset));
  return Status::ok();
}

Status McapFileReader::scan() {
  std::vector<uint8_t> buf;
  if (file_size_ < 2 * sizeof(kMagic) + kRecordPrefix + kFooterBytes)
    return fail(0, "file too short to be MCAP (truncated?)");
  if (Status s = readAt(0, sizeof(kMagic), buf); !s) return s;
  if (std::memcmp(buf.data(), kMagic, sizeof(kMagic)) != 0)
    return fail(0, "magic bytes missing: not an MCAP file");
  uint32_t data_crc = crcOf(0, buf);
  bool in_data = true, saw_header = false;
  uint64_t pos = sizeof(kMagic);
  try {
    while (true) {
      if (file_size_ - pos < kRecordPrefix)
        return fail(pos, "file ends inside a record prefix (truncated, no Footer)");
      std::vector<uint8_t> prefix;
      if (Status s = readAt(pos, kRecordPrefix, prefix); !s) return s;
      const uint8_t op = prefix[0];
      uint64_t len;
      std::memcpy(&len, prefix.data() + 1, sizeof(len));
      if (op == 0x00) return fail(pos, "record with invalid opcode 0 (corrupt)");
      if (len > file_size_ - pos - kRecordPrefix)
        return fail(pos, "record (opcode " + std::to_string(op) + ") declares " + std::to_string(len) +
                             " bytes, more than the file holds (truncated or corrupt)");
      if (!saw_header && op != kOpHeader) return fail(pos, "first record is not a Header");
      // Checked before the record is read into memory (the same bound holds inside chunks, below).
      if (op == kOpMessage && len > kMaxMessageBytes + kMessageFixedBytes)
        return fail(pos, "Message record of " + std::to_string(len) + " bytes, more than the " +
                             std::to_string(kMaxMessageBytes) + " bytes accepted for one message");
      std::vector<uint8_t> content;
      if (Status s = readAt(pos + kRecordPrefix, len, content); !s) return s;
      const uint64_t content_offset = pos + kRecordPrefix;
      if (op == kOpDataEnd && in_data) {
        ByteCursor c(content, path_ + ": MCAP DataEnd record");
        const uint32_t want = c.u32();
        if (check_crc_ && want != 0 && want != data_crc)
          return fail(pos, "data section CRC mismatch (corrupt)");
        in_data = false;
      } else if (op == kOpFooter) {
        ByteCursor c(content, path_ + ": MCAP Footer record");
        const uint64_t summary_start = c.u64();
        const uint64_t summary_offset_start = c.u64();
        const uint32_t summary_crc = c.u32();
        (void)summary_offset_start;
        const uint64_t end = content_offset + len;
        if (file_size_ - end != sizeof(kMagic))
          return fail(end, "Footer is not followed by the closing magic only");
        std::vector<uint8_t> magic;
        if (Status s = readAt(end, sizeof(kMagic), magic); !s) return s;
        if (std::memcmp(magic.data(), kMagic, sizeof(kMagic)) != 0)
          return fail(end, "closing magic bytes missing");
        if (check_crc_ && summary_crc != 0 && summary_start != 0) {
          // From the summary start through the footer's summary_offset_start field.
          const uint64_t crc_end = content_offset + 16;
          if (summary_start > crc_end) return fail(pos, "Footer summary_start points past the footer");
          std::vector<uint8_t> region;
          if (Status s = readAt(summary_start, crc_end - summary_start, region); !s) return s;
          if (crcOf(0, region) != summary_crc) return fail(summary_start, "summary CRC mismatch (corrupt)");
        }
        break;
      } else if (op == kOpHeader) {
        if (saw_header) return fail(pos, "second Header record");
        ByteCursor c(content, path_ + ": MCAP Header record");
        profile_ = c.string();
        saw_header = true;
      } else if (op == kOpChunk && in_data) {
        ByteCursor c(content, path_ + ": MCAP Chunk record at byte " + std::to_string(pos));
        c.u64();  // message_start_time
        c.u64();  // message_end_time
        ChunkLocation loc;
        loc.uncompressed_size = c.u64();
        const uint32_t want_crc = c.u32();
        loc.compression = c.string();
        loc.compressed_size = c.u64();
        loc.records_offset = content_offset + c.position();
        auto packed = c.bytes(loc.compressed_size);
        auto raw = decompressChunk(packed, loc.compression, loc.uncompressed_size);
        if (!raw) return raw.status().withContext(path_ + ": MCAP Chunk at byte " + std::to_string(pos));
        if (check_crc_ && want_crc != 0 && crcOf(0, *raw) != want_crc)
          return fail(pos, "chunk CRC mismatch (corrupt)");
        const auto index = static_cast<int32_t>(chunks_.size());
        chunks_.push_back(loc);
        parseRecords(*raw, index, 0);
      } else if (in_data && (op == kOpSchema || op == kOpChannel || op == kOpMessage)) {
        parseRecord(op, content, -1, content_offset);
      }
      // Other records (indexes, statistics, attachments, metadata, summary copies) are not needed to read
      // the messages; their lengths were checked above.
      if (in_data && check_crc_) {
        data_crc = crcOf(data_crc, prefix);
        data_crc = crcOf(data_crc, content);
      }
      pos = content_offset + len;
    }
  } catch (const StatusError& e) {
    return e.status().code() == StatusCode::BadInput ? e.status() : e.status().withContext(path_);
  }
  std::stable_sort(entries_.begin(), entries_.end(),
                   [](const Entry& a, const Entry& b) { return a.log_time < b.log_time; });
  return Status::ok();
}

void McapFileReader::parseRecords(std::span<const uint8_t> records, int32_t chunk, uint64_t base_offset) {
  ByteCursor c(records, path_ + ": MCAP chunk records");
  while (c.remaining() > 0) {
    const uint8_t op = c.u8();
    const uint64_t len = c.u64();
    const uint64_t at = base_offset + c.position();
    parseRecord(op, c.bytes(len), chunk, at);
  }
}

void McapFileReader::parseRecord(uint8_t op, std::span<const uint8_t> content, int32_t chunk,
                                 uint64_t content_offset) {
  if (op == kOpSchema) {
    ByteCursor c(content, path_ + ": MCAP Schema record");
    const uint16_t id = c.u16();
    std::string name = c.string();
    std::string encoding = c.string();
    const uint32_t n = c.u32();
    auto data = c.bytes(n);
    if (id != 0)  // id 0 is invalid and ignored, as the specification says
      schemas_[id] = {name, {encoding, std::string(reinterpret_cast<const char*>(data.data()), data.size())}};
  } else if (op == kOpChannel) {
    ByteCursor c(content, path_ + ": MCAP Channel record");
    const uint16_t id = c.u16();
    const uint16_t schema_id = c.u16();
    BagTopic t;
    t.name = c.string();
    t.serialization_format = c.string();
    auto meta = c.stringMap();
    if (schema_id != 0) {
      auto s = schemas_.find(schema_id);
      if (s == schemas_.end())
        throw StatusError(Status::badInput(path_ + ": MCAP Channel '" + t.name + "' refers to schema " +
                                           std::to_string(schema_id) + " which is not defined before it"));
      t.type = s->second.first;
      t.definition_encoding = s->second.second.first;
      t.message_definition = s->second.second.second;
    }
    t.offered_qos_profiles = meta["offered_qos_profiles"];
    t.type_description_hash = meta["topic_type_hash"];
    if (topic_of_channel_.count(id)) return;  // a repeated channel record
    auto same =
        std::find_if(topics_.begin(), topics_.end(), [&](const BagTopic& x) { return x.name == t.name; });
    if (same != topics_.end()) {
      topic_of_channel_[id] = static_cast<size_t>(same - topics_.begin());
    } else {
      topic_of_channel_[id] = topics_.size();
      topics_.push_back(std::move(t));
    }
  } else if (op == kOpMessage) {
    if (content.size() < kMessageFixedBytes)
      throw StatusError(Status::badInput(path_ + ": MCAP Message record of " +
                                         std::to_string(content.size()) +
                                         " bytes is shorter than its fixed fields"));
    ByteCursor c(content, path_ + ": MCAP Message record");
    Entry e;
    e.channel = c.u16();
    c.u32();  // sequence
    e.log_time = static_cast<int64_t>(c.u64());
    c.u64();  // publish_time
    auto it = topic_of_channel_.find(e.channel);
    if (it == topic_of_channel_.end())
      throw StatusError(Status::badInput(path_ + ": MCAP Message on channel " + std::to_string(e.channel) +
                                         " which no Channel record defines before it"));
    topics_[it->second].message_count++;
    e.chunk = chunk;
    e.offset = content_offset + kMessageFixedBytes;
    e.size = content.size() - kMessageFixedBytes;
    if (e.size > kMaxMessageBytes)
      throw StatusError(Status::badInput(path_ + ": MCAP Message of " + std::to_string(e.size) +
                                         " bytes, more than the " + std::to_string(kMaxMessageBytes) +
                                         " bytes accepted for one message"));
    entries_.push_back(e);
  }
}

std::map<std::string, int64_t> McapFileReader::chunkCompressions() const {
  std::map<std::string, int64_t> out;
  for (const auto& c : chunks_) ++out[c.compression];
  return out;
}

Status McapFileReader::rewind() {
  cursor_ = 0;
  return Status::ok();
}

Expected<bool> McapFileReader::next(BagMessage& msg) {
  if (cursor_ >= entries_.size()) return false;
  const Entry& e = entries_[cursor_++];
  msg.topic = topics_[topic_of_channel_.at(e.channel)].name;
  msg.log_time_ns = e.log_time;
  if (e.chunk < 0) {
    if (Status s = readAt(e.offset, e.size, msg.data); !s) return s;
    return true;
  }
  if (cached_chunk_ != e.chunk) {
    const ChunkLocation& loc = chunks_[static_cast<size_t>(e.chunk)];
    std::vector<uint8_t> packed;
    if (Status s = readAt(loc.records_offset, loc.compressed_size, packed); !s) return s;
    auto raw = decompressChunk(packed, loc.compression, loc.uncompressed_size);
    if (!raw) return raw.status().withContext(path_);
    cache_ = std::move(*raw);
    cached_chunk_ = e.chunk;
  }
  // Offsets were validated when the chunk was parsed at open; the file is read-only, but check anyway.
  if (e.offset > cache_.size() || e.size > cache_.size() - e.offset)
    return Status::badInput(path_ + ": MCAP chunk changed since it was opened");
  msg.data.assign(cache_.begin() + static_cast<std::ptrdiff_t>(e.offset),
                  cache_.begin() + static_cast<std::ptrdiff_t>(e.offset + e.size));
  return true;
}

}  // namespace tread
