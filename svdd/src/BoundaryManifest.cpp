#include "tread/svdd/BoundaryManifest.hpp"

#include <zlib.h>

#include <fstream>

#include <yaml-cpp/yaml.h>

#include "tread/io/AtomicFile.hpp"
#include "tread/yaml/YamlMapReader.hpp"
#include "tread/yaml/YamlText.hpp"

namespace tread {

namespace {

const char* transformName(FeatureTransform t) {
  return t == FeatureTransform::Sqrt ? "sqrt" : "identity";
}

void emitCv(YAML::Emitter& out, const std::vector<SvddCvCell>& cv) {
  out << YAML::BeginSeq;
  for (const SvddCvCell& c : cv) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "gamma" << YAML::Value << c.gamma << YAML::Key << "nu" << YAML::Value << c.nu;
    out << YAML::Key << "acceptance" << YAML::Value << c.acceptance;
    out << YAML::Key << "heldout" << YAML::Value << c.heldout << YAML::Key << "accepted" << YAML::Value
        << c.accepted << YAML::Key << "folds" << YAML::Value << c.folds_evaluated;
    // An unmeasured volume (the cell failed acceptance first) is written as null, not NaN.
    out << YAML::Key << "volume" << YAML::Value;
    if (std::isfinite(c.volume))
      out << c.volume;
    else
      out << YAML::Null;
    out << YAML::Key << "volume_se" << YAML::Value;
    if (std::isfinite(c.volume_se))
      out << c.volume_se;
    else
      out << YAML::Null;
    out << YAML::Key << "accepts_face" << YAML::Value << c.accepts_face;
    out << YAML::Key << "support_vectors" << YAML::Value << c.support_vectors;
    out << YAML::Key << "eligible" << YAML::Value << c.eligible;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void emitEntry(YAML::Emitter& out, const BoundaryModelEntry& e) {
  out << YAML::BeginMap;
  out << YAML::Key << "present" << YAML::Value << e.present;
  out << YAML::Key << "samples_available" << YAML::Value << e.samples_available;
  if (!e.present) {
    out << YAML::Key << "absent_reason" << YAML::Value << YamlText{e.absent_reason} << YAML::EndMap;
    return;
  }
  out << YAML::Key << "samples_used" << YAML::Value << e.samples_used;
  out << YAML::Key << "file" << YAML::Value << e.file;
  out << YAML::Key << "bytes" << YAML::Value << e.bytes;
  out << YAML::Key << "crc32" << YAML::Value << e.crc32;
  out << YAML::Key << "features" << YAML::Value << YAML::BeginSeq;
  for (const FeatureScale& s : e.scales)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name << YAML::Key
        << "transform" << YAML::Value << transformName(s.transform) << YAML::Key << "scale" << YAML::Value
        << s.scale << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::Key << "gamma" << YAML::Value << e.gamma << YAML::Key << "nu" << YAML::Value << e.nu;
  out << YAML::Key << "radius_squared" << YAML::Value << e.radius_squared;
  out << YAML::Key << "rho" << YAML::Value << e.rho;
  out << YAML::Key << "sum_coefficients" << YAML::Value << e.sum_coefficients;
  out << YAML::Key << "support_vectors" << YAML::Value << e.support_vectors;
  out << YAML::Key << "criterion_met" << YAML::Value << e.criterion_met;
  out << YAML::Key << "mirror_deviations" << YAML::Value << e.mirror_deviations;
  out << YAML::Key << "warnings" << YAML::Value << YamlTexts{e.warnings};
  out << YAML::Key << "box" << YAML::Value << YAML::BeginMap << YAML::Key << "lower" << YAML::Value
      << YAML::Flow << e.box_lower << YAML::Key << "upper" << YAML::Value << YAML::Flow << e.box_upper
      << YAML::EndMap;
  out << YAML::Key << "cv" << YAML::Value;
  emitCv(out, e.cv);
  out << YAML::EndMap;
}

std::vector<SvddCvCell> readCv(YamlMapReader& r, const std::string& file) {
  std::vector<SvddCvCell> cv;
  const YAML::Node seq = r.child("cv");
  if (!seq) return cv;
  if (!seq.IsSequence()) {
    r.fail("cv", "must be a list of cells");
    return cv;
  }
  for (size_t i = 0; i < seq.size(); ++i) {
    YamlMapReader c(seq[i], file, r.path("cv[" + std::to_string(i) + "]"));
    SvddCvCell cell;
    cell.gamma = c.requireDouble("gamma");
    cell.nu = c.requireDouble("nu");
    cell.acceptance = c.requireDouble("acceptance");
    cell.heldout = static_cast<int64_t>(c.requireDouble("heldout"));
    cell.accepted = static_cast<int64_t>(c.requireDouble("accepted"));
    cell.folds_evaluated = c.getInt("folds", 0, 0, 1000);
    const YAML::Node v = c.child("volume");
    cell.volume = v && !v.IsNull() ? v.as<double>(NAN) : NAN;
    const YAML::Node se = c.child("volume_se");
    cell.volume_se = se && !se.IsNull() ? se.as<double>(NAN) : NAN;
    cell.accepts_face = c.getBool("accepts_face", false);
    cell.support_vectors = c.getInt("support_vectors", 0);
    cell.eligible = c.getBool("eligible", false);
    r.adopt(c.finish());
    cv.push_back(cell);
  }
  return cv;
}

std::vector<FeatureScale> readScales(YamlMapReader& r, const std::string& file) {
  std::vector<FeatureScale> scales;
  const YAML::Node seq = r.child("features");
  if (!seq || !seq.IsSequence() || seq.size() == 0) {
    r.fail("features", "must be a non-empty list of {name, transform, scale}");
    return scales;
  }
  for (size_t i = 0; i < seq.size(); ++i) {
    YamlMapReader f(seq[i], file, r.path("features[" + std::to_string(i) + "]"));
    FeatureScale s;
    s.name = f.requireString("name");
    s.transform = f.getChoice("transform", "identity", {"identity", "sqrt"}) == "sqrt"
                      ? FeatureTransform::Sqrt
                      : FeatureTransform::Identity;
    s.scale = f.requireDouble("scale", positiveRange(1e300));
    s.nonnegative = FeatureScaler::isNonnegative(s.name);
    r.adopt(f.finish());
    scales.push_back(std::move(s));
  }
  return scales;
}

/// One model's entry into `e`. @return the first problem of the entry (its reader is a copy: what it
/// records must be returned, not left in it).
Status readEntry(YamlMapReader r, const std::string& file, BoundaryModelEntry& e) {
  e.present = r.getBool("present", false);
  e.samples_available = r.getInt64("samples_available", 0, 0, INT64_MAX);
  if (!e.present) {
    e.absent_reason = r.getString("absent_reason", "");
    return r.finish();
  }
  e.samples_used = r.requireInt64("samples_used", 0, INT64_MAX);
  e.file = r.requireString("file");
  e.bytes = static_cast<uint64_t>(r.requireInt64("bytes", 0, INT64_MAX));
  e.crc32 = static_cast<uint32_t>(r.requireInt64("crc32", 0, UINT32_MAX));
  e.scales = readScales(r, file);
  e.gamma = r.requireDouble("gamma", positiveRange(1e300));
  e.nu = r.requireDouble("nu", ValueRange{0.0, 1.0, true});
  e.radius_squared = r.requireDouble("radius_squared", closedRange(0.0, 1e300));
  e.rho = r.requireDouble("rho");
  e.sum_coefficients = r.requireDouble("sum_coefficients", positiveRange(1e300));
  e.support_vectors = r.getInt("support_vectors", 0);
  e.criterion_met = r.getBool("criterion_met", false);
  e.mirror_deviations = r.getBool("mirror_deviations", false);
  e.warnings = r.getStrings("warnings");
  YamlMapReader box = r.childReader("box");
  e.box_lower = box.getDoubles("lower");
  e.box_upper = box.getDoubles("upper");
  r.adopt(box.finish());
  e.cv = readCv(r, file);
  if (e.box_lower.size() != e.scales.size() || e.box_upper.size() != e.scales.size())
    r.fail("box", "must have one lower and one upper value per feature");
  for (size_t i = 0; i < e.box_lower.size() && i < e.box_upper.size(); ++i)
    if (!(e.box_lower[i] < e.box_upper[i])) {
      r.fail("box", "must have lower < upper for every feature (feature " + std::to_string(i) + ")");
      break;
    }
  return r.finish();
}

}  // namespace

const char* boundaryKindName(BoundaryKind kind) {
  return kind == BoundaryKind::Moving ? "moving" : "single_scan";
}

Status writeBoundaryManifest(const std::string& path, const BoundaryManifest& m) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "format_version" << YAML::Value << m.format_version;
  out << YAML::Key << "key" << YAML::Value << YAML::BeginMap << YAML::Key << "robot" << YAML::Value
      << YamlText{m.key.robot} << YAML::Key << "sensor" << YAML::Value << YamlText{m.key.sensor} << YAML::Key
      << "terrain" << YAML::Value << YamlText{m.key.terrain} << YAML::EndMap;
  out << YAML::Key << "sensor" << YAML::Value << YAML::BeginMap << YAML::Key << "beam_count" << YAML::Value
      << m.beam_count << YAML::Key << "angle_min" << YAML::Value << m.angle_min << YAML::Key
      << "angle_increment" << YAML::Value << m.angle_increment << YAML::EndMap;
  out << YAML::Key << "feature_config_hash" << YAML::Value << m.feature_config_hash;
  out << YAML::Key << "calibration_hash" << YAML::Value << m.calibration_hash;
  out << YAML::Key << "samples" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "files" << YAML::Value << YamlTexts{m.sample_files};
  out << YAML::Key << "sources" << YAML::Value << YamlTexts{m.sources};
  out << YAML::Key << "total" << YAML::Value << m.samples_total;
  out << YAML::Key << "with_d" << YAML::Value << m.samples_with_d;
  out << YAML::Key << "subsample" << YAML::Value << m.subsample;
  out << YAML::Key << "seed" << YAML::Value << m.seed;
  out << YAML::EndMap;
  out << YAML::Key << "created" << YAML::Value << m.created;
  out << YAML::Key << "tool_version" << YAML::Value << m.tool_version;
  out << YAML::Key << "models" << YAML::Value << YAML::BeginMap;
  for (BoundaryKind kind : kBoundaryKinds) {
    out << YAML::Key << boundaryKindName(kind) << YAML::Value;
    emitEntry(out, m.entry(kind));
  }
  out << YAML::EndMap << YAML::EndMap;
  if (!out.good()) return Status::internal(path + ": cannot format the manifest: " + out.GetLastError());
  return writeFileAtomic(path, std::string(out.c_str()) + "\n");
}

Expected<BoundaryManifest> readBoundaryManifest(const std::string& path) {
  auto root = loadYamlFile(path);
  if (!root) return root.status();
  YamlMapReader r(*root, path);
  BoundaryManifest m;
  m.format_version = r.getInt("format_version", 0, 1, 1 << 30);
  if (m.format_version > kBoundaryFormatVersion)
    return Status::badInput(path + ": format_version " + std::to_string(m.format_version) +
                            " is newer than this tread reads (" + std::to_string(kBoundaryFormatVersion) +
                            "): update tread");
  YamlMapReader key = r.childReader("key");
  m.key = {key.requireString("robot"), key.requireString("sensor"), key.requireString("terrain")};
  if (Status s = key.finish(); !s) return s;
  YamlMapReader sensor = r.childReader("sensor");
  m.beam_count = sensor.getInt("beam_count", 0, 1, 1 << 20);
  m.angle_min = sensor.requireDouble("angle_min");
  m.angle_increment = sensor.requireDouble("angle_increment");
  if (Status s = sensor.finish(); !s) return s;
  m.feature_config_hash = r.requireString("feature_config_hash");
  m.calibration_hash = r.getString("calibration_hash", "");
  YamlMapReader samples = r.childReader("samples");
  m.sample_files = samples.getStrings("files");
  m.sources = samples.getStrings("sources");
  m.samples_total = samples.getInt64("total", 0, 0, INT64_MAX);
  m.samples_with_d = samples.getInt64("with_d", 0, 0, INT64_MAX);
  m.subsample = samples.getInt64("subsample", 0, 0, INT64_MAX);
  m.seed = samples.getUint64("seed", 1);
  if (Status s = samples.finish(); !s) return s;
  m.created = r.getString("created", "");
  m.tool_version = r.getString("tool_version", "");
  YamlMapReader models = r.childReader("models");
  for (BoundaryKind kind : kBoundaryKinds) {
    if (!models.has(boundaryKindName(kind))) {
      models.fail(boundaryKindName(kind), "is missing (a model entry, present or absent, is required)");
      continue;
    }
    if (Status s = readEntry(models.childReader(boundaryKindName(kind)), path, m.entry(kind)); !s) return s;
  }
  if (Status s = models.finish(); !s) return s;
  if (Status s = r.finish(); !s) return s;
  for (BoundaryKind kind : kBoundaryKinds)
    for (const FeatureScale& s : m.entry(kind).scales)
      if (!FeatureScaler::isKnownFeature(s.name))
        return Status::badInput(path + ": models." + boundaryKindName(kind) + ": unknown feature '" + s.name +
                                "'");
  return m;
}

Expected<std::pair<uint64_t, uint32_t>> fileSizeAndCrc(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::notFound(path + ": cannot open");
  uLong crc = crc32(0L, Z_NULL, 0);
  uint64_t bytes = 0;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    crc = crc32(crc, reinterpret_cast<const Bytef*>(buf), static_cast<uInt>(in.gcount()));
    bytes += static_cast<uint64_t>(in.gcount());
  }
  if (in.bad()) return Status::ioError(path + ": read failed");
  return std::pair<uint64_t, uint32_t>{bytes, static_cast<uint32_t>(crc)};
}

}  // namespace tread
