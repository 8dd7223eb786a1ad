#include "tread/io/BeamTableFile.hpp"

#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "tread/core/Limits.hpp"
#include "tread/io/AtomicFile.hpp"
#include "tread/yaml/YamlText.hpp"

namespace tread {
namespace {

constexpr char kMagic[8] = {'T', 'R', 'D', 'B', 'E', 'A', 'M', '1'};

size_t typeSize(BeamColumnType t) {
  return t == BeamColumnType::U8 ? 1 : 4;
}

size_t recordSize(const BeamTableHeader& h) {
  size_t s = 8;
  for (const auto& c : h.columns) s += typeSize(c.type) * static_cast<size_t>(h.beam_count);
  return s;
}

std::string headerYaml(const BeamTableHeader& h) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << YamlText{h.kind} << YAML::Key << "beam_count"
      << YAML::Value << h.beam_count << YAML::Key << "columns" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : h.columns)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << YamlText{c.name} << YAML::Key
        << "type" << YAML::Value << (c.type == BeamColumnType::U8 ? "u8" : "f32") << YAML::EndMap;
  out << YAML::EndSeq << YAML::Key << "meta" << YAML::Value << YamlTextMap{h.meta} << YAML::EndMap;
  return out.c_str();
}

void encodeRecord(const BeamTableHeader& h, const BeamTableRecord& r, std::vector<uint8_t>& buf) {
  buf.resize(recordSize(h));
  uint8_t* p = buf.data();
  std::memcpy(p, &r.stamp_ns, 8);
  p += 8;
  for (size_t c = 0; c < h.columns.size(); ++c) {
    const auto& col = r.columns[c];
    if (h.columns[c].type == BeamColumnType::U8) {
      for (int i = 0; i < h.beam_count; ++i) {
        const float v = col[static_cast<size_t>(i)];
        *p++ = static_cast<uint8_t>(v >= 0.0f && v <= 255.0f ? v : 0.0f);
      }
    } else if (h.beam_count > 0) {  // no memcpy from a null pointer for a table of 0 beams
      std::memcpy(p, col.data(), 4 * static_cast<size_t>(h.beam_count));
      p += 4 * static_cast<size_t>(h.beam_count);
    }
  }
}

}  // namespace

int BeamTableHeader::columnIndex(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return static_cast<int>(i);
  return -1;
}

int BeamTable::find(int64_t stamp_ns) const {
  auto it = by_stamp.find(stamp_ns);
  return it == by_stamp.end() ? -1 : it->second;
}

Expected<BeamTableWriter> BeamTableWriter::create(const std::string& path, const BeamTableHeader& header) {
  auto file = AtomicFileWriter::create(path);
  if (!file) return file.status();
  BeamTableWriter w;
  w.file_ = std::move(*file);
  w.header_ = header;
  const std::string yaml = headerYaml(header);
  const auto len = static_cast<uint32_t>(yaml.size());
  // A short write here surfaces in close(): the writer checks the stream's error state before renaming.
  const bool ok =
      w.file_.write(kMagic, 8) && w.file_.write(&len, 4) && w.file_.write(yaml.data(), yaml.size());
  if (!ok) return Status::ioError(path + ": write failed");
  return w;
}

Status BeamTableWriter::append(const BeamTableRecord& r) {
  if (!file_.isOpen()) return Status::internal(file_.path() + ": writer is closed");
  if (r.columns.size() != header_.columns.size())
    return Status::badInput(file_.path() + ": record has " + std::to_string(r.columns.size()) +
                            " columns, header " + std::to_string(header_.columns.size()));
  for (const auto& c : r.columns)
    if (static_cast<int>(c.size()) != header_.beam_count)
      return Status::badInput(file_.path() + ": record column has " + std::to_string(c.size()) +
                              " bins, header " + std::to_string(header_.beam_count));
  encodeRecord(header_, r, buf_);
  if (!file_.write(buf_.data(), buf_.size())) {
    // The commit of a failed write says why (a full disk or a size limit is the user's to fix: exit 2 with
    // the reason) and removes the temporary; close() then returns the same.
    failed_ = file_.commit();
    if (failed_.isOk()) failed_ = Status::ioError(file_.path() + ": write failed");
    return failed_;
  }
  return Status::ok();
}

Status BeamTableWriter::close() {
  if (!failed_.isOk()) return failed_;
  if (!file_.isOpen()) return Status::ok();
  return file_.commit();
}

namespace {

/// The header YAML of a table (the bytes after the magic and length). @return BadInput naming the file.
Expected<BeamTableHeader> parseHeader(const std::string& path, const std::string& yaml) {
  BeamTableHeader header;
  try {
    const YAML::Node h = YAML::Load(yaml);
    header.kind = h["kind"].as<std::string>();
    // Read wide, so that a count past an int is named as such rather than as yaml-cpp's "bad conversion".
    const auto beam_count = h["beam_count"].as<int64_t>();
    if (beam_count < 0 || beam_count > kMaxRangesPerScan)
      return Status::badInput(path + ": beam_count " + std::to_string(beam_count) + " outside [0, " +
                              std::to_string(kMaxRangesPerScan) + "]");
    header.beam_count = static_cast<int>(beam_count);
    for (const auto& c : h["columns"]) {
      const auto type = c["type"].as<std::string>();
      if (type != "u8" && type != "f32") return Status::badInput(path + ": unknown column type " + type);
      header.columns.push_back(
          {c["name"].as<std::string>(), type == "u8" ? BeamColumnType::U8 : BeamColumnType::F32});
    }
    if (h["meta"])
      for (const auto& kv : h["meta"]) header.meta[kv.first.as<std::string>()] = kv.second.as<std::string>();
  } catch (const YAML::Exception& e) {
    return Status::badInput(path + ": bad header: " + e.what());
  }
  if (header.beam_count > kMaxBeamCount)
    return Status::badInput(path + ": beam_count " + std::to_string(header.beam_count) + " above the " +
                            std::to_string(kMaxBeamCount) + " accepted");
  return header;
}

}  // namespace

Expected<BeamTableHeader> readBeamTableHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::notFound(path + ": cannot open");
  char head[12];
  if (!in.read(head, sizeof head) || std::memcmp(head, kMagic, 8) != 0)
    return Status::badInput(path + ": not a tread beam table (bad magic)");
  uint32_t len = 0;
  std::memcpy(&len, head + 8, 4);
  if (len > kMaxYamlBytes) return Status::badInput(path + ": header of " + std::to_string(len) + " bytes");
  std::string yaml(len, '\0');
  if (!in.read(yaml.data(), len)) return Status::badInput(path + ": truncated header");
  return parseHeader(path, yaml);
}

Expected<BeamTable> readBeamTable(const std::string& path) {
  auto bytes = readFile(path);
  if (!bytes) return bytes.status();
  const std::string& b = *bytes;
  if (b.size() < 12 || std::memcmp(b.data(), kMagic, 8) != 0)
    return Status::badInput(path + ": not a tread beam table (bad magic)");
  uint32_t len = 0;
  std::memcpy(&len, b.data() + 8, 4);
  if (12 + static_cast<size_t>(len) > b.size()) return Status::badInput(path + ": truncated header");
  BeamTable t;
  auto header = parseHeader(path, b.substr(12, len));
  if (!header) return header.status();
  t.header = std::move(*header);
  const size_t rs = recordSize(t.header);
  const size_t body = b.size() - 12 - len;
  if (body % rs != 0)
    return Status::badInput(path + ": truncated: " + std::to_string(body % rs) +
                            " bytes after the last whole scan");
  const size_t n = body / rs;
  t.records.resize(n);
  const auto* p = reinterpret_cast<const uint8_t*>(b.data()) + 12 + len;
  const auto nb = static_cast<size_t>(t.header.beam_count);
  for (size_t k = 0; k < n; ++k) {
    auto& r = t.records[k];
    std::memcpy(&r.stamp_ns, p, 8);
    p += 8;
    r.columns.resize(t.header.columns.size());
    for (size_t c = 0; c < t.header.columns.size(); ++c) {
      r.columns[c].resize(nb);
      if (t.header.columns[c].type == BeamColumnType::U8) {
        for (size_t i = 0; i < nb; ++i) r.columns[c][i] = static_cast<float>(*p++);
      } else if (nb > 0) {  // a table of 0 beams has empty columns: no memcpy from or to a null pointer
        std::memcpy(r.columns[c].data(), p, 4 * nb);
        p += 4 * nb;
      }
    }
    if (!t.by_stamp.emplace(r.stamp_ns, static_cast<int>(k)).second)
      return Status::badInput(path + ": scan " + std::to_string(k) + ": duplicate stamp " +
                              std::to_string(r.stamp_ns));
  }
  return t;
}

Status writeBeamTable(const std::string& path, const BeamTable& table) {
  auto w = BeamTableWriter::create(path, table.header);
  if (!w) return w.status();
  for (const auto& r : table.records)
    if (Status s = w->append(r); !s.isOk()) return s;
  return w->close();
}

Status writeBeamTableCsv(const std::string& path, const BeamTable& table) {
  std::ostringstream out;
  out << "stamp_ns,bin";
  // Shortest text that reads back to the same float (std::to_chars); 0.1f stays "0.1".
  const auto put = [&out](float v) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    out.write(buf, res.ptr - buf);
  };
  for (const auto& c : table.header.columns) out << "," << c.name;
  out << "\n";
  for (const auto& r : table.records)
    for (int i = 0; i < table.header.beam_count; ++i) {
      out << r.stamp_ns << "," << i;
      for (const auto& c : r.columns) {
        out << ",";
        put(c[static_cast<size_t>(i)]);
      }
      out << "\n";
    }
  return writeFileAtomic(path, out.str());
}

}  // namespace tread
