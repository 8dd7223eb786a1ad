#include "tread/io/SamplesFile.hpp"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <set>

#include <yaml-cpp/yaml.h>

#include "tread/core/InputFile.hpp"
#include "tread/core/JoinedText.hpp"
#include "tread/core/Limits.hpp"
#include "tread/core/NumberText.hpp"
#include "tread/io/AtomicFile.hpp"
#include "tread/yaml/YamlMapReader.hpp"
#include "tread/yaml/YamlText.hpp"

namespace tread {
namespace {

// The records are copied field by field from host memory: the file is little-endian, so is every target.
static_assert(std::endian::native == std::endian::little, "SamplesFile assumes a little-endian host");

constexpr char kMagic[8] = {'T', 'R', 'D', 'S', 'M', 'P', 'L', '1'};
constexpr size_t kPreambleBytes = 12;  // magic + header length
// Records are encoded and decoded in blocks of this many: one large read or write per block, bounded memory.
constexpr size_t kBlockRecords = 65536;
constexpr int64_t kMaxSamples = int64_t{1} << 40;
constexpr size_t kMaxMaterials = 256;  // Sample::material is a uint8
// Two angle tables are the same sensor when they agree to this [rad] (YAML round trip is exact at 17 digits).
constexpr double kAngleTolerance = 1e-9;

void encode(const Sample& s, uint8_t* p) {
  std::memcpy(p, &s.stamp_ns, 8);
  std::memcpy(p + 8, &s.source, 4);
  std::memcpy(p + 12, &s.bin, 2);
  p[14] = s.material;
  p[15] = s.d_valid;
  std::memcpy(p + 16, s.features.data(), 20);
  std::memcpy(p + 36, &s.x, 4);
  std::memcpy(p + 40, &s.y, 4);
}

void decode(const uint8_t* p, Sample& s) {
  std::memcpy(&s.stamp_ns, p, 8);
  std::memcpy(&s.source, p + 8, 4);
  std::memcpy(&s.bin, p + 12, 2);
  s.material = p[14];
  s.d_valid = p[15];
  std::memcpy(s.features.data(), p + 16, 20);
  std::memcpy(&s.x, p + 36, 4);
  std::memcpy(&s.y, p + 40, 4);
}

std::string headerYaml(const SamplesHeader& h, size_t count) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);  // exact round trip of the angle table
  out << YAML::BeginMap;
  out << YAML::Key << "format_version" << YAML::Value << h.format_version;
  out << YAML::Key << "robot" << YAML::Value << YamlText{h.robot};
  out << YAML::Key << "sensor_id" << YAML::Value << YamlText{h.sensor_id};
  out << YAML::Key << "beam_count" << YAML::Value << h.beam_count;
  out << YAML::Key << "angle_min" << YAML::Value << h.angle_min;
  out << YAML::Key << "angle_increment" << YAML::Value << h.angle_increment;
  out << YAML::Key << "feature_config_hash" << YAML::Value << h.feature_config_hash;
  out << YAML::Key << "calibration_hash" << YAML::Value << h.calibration_hash;
  out << YAML::Key << "collection" << YAML::Value << YamlText{h.collection};
  out << YAML::Key << "margin" << YAML::Value << h.margin;
  out << YAML::Key << "horizon" << YAML::Value << h.horizon;
  out << YAML::Key << "features" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const char* f : kSampleFeatureNames) out << f;
  out << YAML::EndSeq;
  out << YAML::Key << "samples" << YAML::Value << count;
  out << YAML::Key << "sources" << YAML::Value << YamlTexts{h.sources};
  out << YAML::Key << "materials" << YAML::Value << YamlTexts{h.materials};
  out << YAML::Key << "meta" << YAML::Value << YamlTextMap{h.meta} << YAML::EndMap;
  return out.c_str();
}

/// Every record against its header: its indices, its bin, its d flag and finite features (a collector writes
/// nothing else, so anything else is a corrupt file, refused by name rather than trained on).
Status checkRecords(const std::string& path, const SamplesHeader& h, const std::vector<Sample>& samples) {
  // The message prefix is built only for a bad record: files hold millions of them.
  auto which = [&](size_t i) { return path + ": sample " + std::to_string(i) + ": "; };
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (s.source >= h.sources.size() || s.material >= h.materials.size())
      return Status::badInput(which(i) + "source " + std::to_string(s.source) + " or material " +
                              std::to_string(s.material) + " out of range (" +
                              std::to_string(h.sources.size()) + " sources, " +
                              std::to_string(h.materials.size()) + " materials)");
    if (s.bin >= h.beam_count)
      return Status::badInput(which(i) + "bin " + std::to_string(s.bin) + " out of range (" +
                              std::to_string(h.beam_count) + " beams)");
    if (s.d_valid > 1)
      return Status::badInput(which(i) + "d_valid " + std::to_string(s.d_valid) + " is neither 0 nor 1");
    // The collector stores d as 0 where it is not available: another value there is a damaged record.
    if (s.d_valid == 0 && s.features[0] != 0.0f)
      return Status::badInput(which(i) + "d " + messageText(s.features[0]) +
                              " with d_valid 0 (a sample without d stores d as 0)");
    for (size_t f = 0; f < s.features.size(); ++f)
      if (!std::isfinite(s.features[f]))
        return Status::badInput(which(i) + "feature '" + std::string(kSampleFeatureNames[f]) +
                                "' is not a finite number");
  }
  return Status::ok();
}

using FilePtr = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

/// Reads the free-form meta map (string to string) without letting yaml-cpp throw.
void readMeta(YamlMapReader& r, std::map<std::string, std::string>& meta) {
  const YAML::Node m = r.child("meta");
  if (!m) return;
  if (!m.IsMap()) return r.fail("meta", "must be a map of strings");
  for (const auto& kv : m) {
    if (!kv.first.IsScalar() || !kv.second.IsScalar()) return r.fail("meta", "must be a map of strings");
    meta[kv.first.Scalar()] = kv.second.Scalar();
  }
}

void requireKey(YamlMapReader& r, const char* key) {
  if (!r.has(key)) r.fail(key, "is missing");
}

Status parseHeader(const std::string& path, const std::string& text, SamplesHeader& h, int64_t& count) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::badInput(path + ": bad header: " + e.what());
  }
  YamlMapReader r(node, path, "");
  for (const char* key : {"format_version", "robot", "sensor_id", "beam_count", "angle_min",
                          "angle_increment", "feature_config_hash", "calibration_hash", "collection",
                          "features", "samples", "sources", "materials"})
    requireKey(r, key);
  h.format_version = r.getInt("format_version", 0, 1, 1 << 30);
  if (r.status().isOk() && h.format_version > kSamplesFormatVersion)
    return Status::badInput(path + ": samples format version " + std::to_string(h.format_version) +
                            " is newer than this tread reads (" + std::to_string(kSamplesFormatVersion) +
                            "): update tread");
  h.robot = r.getString("robot", "");
  h.sensor_id = r.getString("sensor_id", "");
  h.beam_count = r.getInt("beam_count", 0, 1, kMaxBeamCount);
  h.angle_min = r.getDouble("angle_min", 0.0, closedRange(-10.0, 10.0));
  h.angle_increment = r.getDouble("angle_increment", 0.0, closedRange(-10.0, 10.0));
  if (r.status().isOk() && h.angle_increment == 0.0) r.fail("angle_increment", "must not be 0");
  h.feature_config_hash = r.getString("feature_config_hash", "");
  h.calibration_hash = r.getString("calibration_hash", "");
  h.collection = r.getChoice("collection", "footprint", {"footprint", "corridor", "mixed"});
  h.margin = r.getDouble("margin", 0.0, closedRange(0.0, 100.0));
  h.horizon = r.getDouble("horizon", 0.0, closedRange(0.0, 1e6));
  const std::vector<std::string> features = r.getStrings("features");
  const double n = r.getDouble("samples", 0.0, closedRange(0.0, static_cast<double>(kMaxSamples)));
  h.sources = r.getStrings("sources");
  h.materials = r.getStrings("materials");
  readMeta(r, h.meta);
  if (Status s = r.finish(); !s) return s;
  if (features != std::vector<std::string>(kSampleFeatureNames.begin(), kSampleFeatureNames.end()))
    return Status::badInput(path + ": header key 'features' must be [d, r, residual, step, score]");
  if (h.materials.size() > kMaxMaterials) return Status::badInput(path + ": more than 256 materials");
  if (n != std::floor(n)) return Status::badInput(path + ": header key 'samples' must be a whole number");
  count = static_cast<int64_t>(n);
  return Status::ok();
}

/// Reads `count` records in blocks, checking their indices.
Status readRecords(const std::string& path, std::FILE* f, int64_t count, SampleSet& set) {
  set.samples.resize(static_cast<size_t>(count));
  std::vector<uint8_t> buf(kBlockRecords * kSampleRecordBytes);
  size_t done = 0;
  while (done < set.samples.size()) {
    const size_t n = std::min(kBlockRecords, set.samples.size() - done);
    if (std::fread(buf.data(), kSampleRecordBytes, n, f) != n)
      return Status::badInput(path + ": truncated: the header announces " + std::to_string(count) +
                              " samples, the file ends before sample " + std::to_string(done + n));
    for (size_t k = 0; k < n; ++k) decode(buf.data() + k * kSampleRecordBytes, set.samples[done + k]);
    done += n;
  }
  if (std::fgetc(f) != EOF)
    return Status::badInput(path + ": bytes after the " + std::to_string(count) +
                            " samples the header announces");
  return checkRecords(path, set.header, set.samples);
}

bool sameSensor(const SamplesHeader& a, const SamplesHeader& b) {
  return a.sensor_id == b.sensor_id && a.beam_count == b.beam_count &&
         std::abs(a.angle_min - b.angle_min) <= kAngleTolerance &&
         std::abs(a.angle_increment - b.angle_increment) <= kAngleTolerance;
}

/// BadInput naming both files when `b` cannot be merged into a set started from `a`.
Status checkMergeable(const SamplesHeader& a, const std::string& name_a, const SamplesHeader& b,
                      const std::string& name_b) {
  std::string what;
  if (!sameSensor(a, b))
    what = "different sensors ('" + a.sensor_id + "' " + std::to_string(a.beam_count) + " beams vs '" +
           b.sensor_id + "' " + std::to_string(b.beam_count) + " beams, or a different angle table)";
  else if (a.robot != b.robot)
    what = "different robots ('" + a.robot + "' vs '" + b.robot + "')";
  else if (a.feature_config_hash != b.feature_config_hash)
    what = "different feature configurations (hash " + a.feature_config_hash + " vs " +
           b.feature_config_hash + "): collect both with the same features.yaml";
  if (what.empty()) return Status::ok();
  return Status::badInput(name_b + ": cannot merge with " + name_a + ": " + what);
}

/// Index of `name` in `list`, appending it when absent.
size_t indexOf(std::vector<std::string>& list, const std::string& name) {
  for (size_t i = 0; i < list.size(); ++i)
    if (list[i] == name) return i;
  list.push_back(name);
  return list.size() - 1;
}

/// Header fields that may differ between merged files: equal values stay, differing ones are summarised.
void mergeLooseFields(SamplesHeader& into, const SamplesHeader& h) {
  if (into.calibration_hash != h.calibration_hash) into.calibration_hash = "mixed";
  if (into.collection != h.collection) into.collection = "mixed";
  into.margin = std::max(into.margin, h.margin);
  into.horizon = std::max(into.horizon, h.horizon);
  for (auto it = into.meta.begin(); it != into.meta.end();) {
    auto other = h.meta.find(it->first);
    it = other == h.meta.end() || other->second != it->second ? into.meta.erase(it) : std::next(it);
  }
}

}  // namespace

Status writeSamplesFile(const std::string& path, const SampleSet& set) {
  const SamplesHeader& h = set.header;
  if (h.materials.size() > kMaxMaterials) return Status::badInput(path + ": more than 256 materials");
  if (Status s = checkRecords(path, h, set.samples); !s) return s;
  auto file = AtomicFileWriter::create(path);
  if (!file) return file.status();
  AtomicFileWriter& out = *file;
  const std::string yaml = headerYaml(h, set.samples.size());
  const auto len = static_cast<uint32_t>(yaml.size());
  bool ok = out.write(kMagic, 8) && out.write(&len, 4) && out.write(yaml.data(), yaml.size());
  std::vector<uint8_t> buf(kBlockRecords * kSampleRecordBytes);
  for (size_t done = 0; ok && done < set.samples.size();) {
    const size_t n = std::min(kBlockRecords, set.samples.size() - done);
    for (size_t k = 0; k < n; ++k) encode(set.samples[done + k], buf.data() + k * kSampleRecordBytes);
    ok = out.write(buf.data(), n * kSampleRecordBytes);
    done += n;
  }
  if (!ok) return Status::ioError(path + ": write failed");
  return out.commit();
}

Expected<SampleSet> readSamplesFile(const std::string& path) {
  // One rule for every input (core/InputFile): a folder, FIFO, device or link loop is BadInput by name.
  if (Status s = checkInputFile(path); !s) return s;
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  FilePtr f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (ec || !f) return Status::ioError(path + ": cannot open");
  char pre[kPreambleBytes];
  const size_t got = std::fread(pre, 1, kPreambleBytes, f.get());
  if (got < sizeof kMagic || std::memcmp(pre, kMagic, sizeof kMagic) != 0)
    return Status::badInput(path + ": not a tread samples file (bad magic)");
  if (got < kPreambleBytes)  // the magic, then the file ends before the header's length
    return Status::badInput(path + ": truncated header (" + std::to_string(got) + " bytes)");
  uint32_t len = 0;
  std::memcpy(&len, pre + 8, 4);
  // The header length and the sample count come from the file: both are checked against its size before
  // anything is allocated (core/Limits.hpp), so a corrupt length cannot ask for gigabytes.
  if (len > kMaxYamlBytes || len > size - kPreambleBytes)
    return Status::badInput(path + ": truncated header");
  std::string text(len, '\0');
  if (std::fread(text.data(), 1, len, f.get()) != len) return Status::badInput(path + ": truncated header");
  SampleSet set;
  int64_t count = 0;
  if (Status s = parseHeader(path, text, set.header, count); !s) return s;
  const uint64_t holds = (size - kPreambleBytes - len) / kSampleRecordBytes;
  if (static_cast<uint64_t>(count) > holds)
    return Status::badInput(path + ": truncated: the header announces " + std::to_string(count) +
                            " samples, the file holds " + std::to_string(holds));
  if (Status s = readRecords(path, f.get(), count, set); !s) return s;
  return set;
}

Expected<SampleSet> mergeSampleSets(std::vector<SampleSet> sets, const std::vector<std::string>& names) {
  if (sets.empty()) return Status::badInput("merge samples: no files given");
  if (names.size() != sets.size()) return Status::internal("merge samples: names and sets differ in size");
  SampleSet out;
  out.header = sets.front().header;
  out.header.sources.clear();
  out.header.materials.clear();
  for (size_t i = 0; i < sets.size(); ++i) {
    SampleSet& set = sets[i];
    if (Status s = checkMergeable(sets.front().header, names.front(), set.header, names[i]); !s) return s;
    mergeLooseFields(out.header, set.header);
    std::vector<uint32_t> source_map, material_map;
    for (const auto& s : set.header.sources)
      source_map.push_back(static_cast<uint32_t>(indexOf(out.header.sources, s)));
    for (const auto& m : set.header.materials)
      material_map.push_back(static_cast<uint32_t>(indexOf(out.header.materials, m)));
    if (out.header.materials.size() > kMaxMaterials)
      return Status::badInput(names[i] + ": merged materials exceed 256");
    if (Status s = checkRecords(names[i], set.header, set.samples); !s) return s;
    for (Sample s : set.samples) {
      s.source = source_map[s.source];
      s.material = static_cast<uint8_t>(material_map[s.material]);
      out.samples.push_back(s);
    }
    set.samples = {};  // release as we go: merged sets can be large
  }
  out.header.meta["merged_from"] = joinedText(names);
  return out;
}

}  // namespace tread
