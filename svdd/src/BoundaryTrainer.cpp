#include "tread/svdd/BoundaryTrainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <numeric>
#include <optional>
#include <random>

#include "tread/core/JoinedText.hpp"
#include "tread/core/NumberText.hpp"
#include "tread/svdd/Boundary.hpp"
#include "tread/svdd/FeatureScaler.hpp"
#include "tread/yaml/YamlMapReader.hpp"

namespace tread {

namespace {

std::string utcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// A seeded subset of at most n of `rows`, back in their original (time) order: the CV folds are
/// contiguous blocks of time, so the order must survive subsampling.
std::vector<size_t> subsampleInTimeOrder(std::vector<size_t> rows, int64_t n, uint64_t seed) {
  if (static_cast<int64_t>(rows.size()) > n) {
    std::mt19937_64 rng(seed);
    // Partial Fisher-Yates: the first n entries are a uniform sample without replacement.
    for (int64_t i = 0; i < n; ++i) {
      std::uniform_int_distribution<size_t> pick(static_cast<size_t>(i), rows.size() - 1);
      std::swap(rows[static_cast<size_t>(i)], rows[pick(rng)]);
    }
    rows.resize(static_cast<size_t>(n));
    std::sort(rows.begin(), rows.end());
  }
  return rows;
}

/// Sample indices of the terrain, ordered by drive (source) and time.
std::vector<size_t> terrainRowsInTimeOrder(const SampleSet& set, int material, bool need_d) {
  std::vector<size_t> rows;
  for (size_t i = 0; i < set.samples.size(); ++i) {
    const Sample& s = set.samples[i];
    if (s.material == material && (!need_d || s.d_valid)) rows.push_back(i);
  }
  std::stable_sort(rows.begin(), rows.end(), [&](size_t a, size_t b) {
    const Sample& x = set.samples[a];
    const Sample& y = set.samples[b];
    return x.source != y.source ? x.source < y.source : x.stamp_ns < y.stamp_ns;
  });
  return rows;
}

Eigen::MatrixXd featureMatrix(const SampleSet& set, const std::vector<size_t>& rows,
                              const std::vector<int>& columns) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(columns.size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t k = 0; k < columns.size(); ++k)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) =
          set.samples[rows[i]].features[static_cast<size_t>(columns[k])];
  return m;
}

Expected<std::vector<int>> featureColumns(const std::vector<std::string>& names, const char* kind) {
  if (names.empty()) return Status::badInput(std::string("the ") + kind + " feature list is empty");
  std::vector<int> cols;
  for (const std::string& n : names) {
    const int c = beamFeatureColumn(n);
    if (c < 0)
      return Status::badInput(std::string("unknown ") + kind + " feature '" + n +
                              "' (known: d, r, residual, step, score)");
    if (std::find(cols.begin(), cols.end(), c) != cols.end())
      return Status::badInput(std::string("feature '") + n + "' is listed twice for " + kind);
    cols.push_back(c);
  }
  return cols;
}

struct ModelResult {
  BoundaryModelEntry entry;
  std::shared_ptr<const SvddModel> model;
  std::string report;
};

/// Trains one model; an absent model (too few samples) is a result, not an error.
Expected<ModelResult> trainModel(const SampleSet& set, int material, BoundaryKind kind,
                                 const std::vector<std::string>& names, const BoundaryTrainingConfig& cfg) {
  const char* kind_name = boundaryKindName(kind);
  auto columns = featureColumns(names, kind_name);
  if (!columns) return columns.status();
  const bool need_d = std::find(names.begin(), names.end(), "d") != names.end();
  const std::vector<size_t> all = terrainRowsInTimeOrder(set, material, need_d);
  ModelResult out;
  out.entry.samples_available = static_cast<int64_t>(all.size());
  if (static_cast<int64_t>(all.size()) < cfg.min_samples) {
    out.entry.absent_reason = std::to_string(all.size()) + (need_d ? " samples with d" : " samples") +
                              ", the minimum is " + std::to_string(cfg.min_samples);
    return out;
  }
  const std::vector<size_t> rows = subsampleInTimeOrder(all, cfg.subsample, cfg.selection.seed);
  const Eigen::MatrixXd raw = featureMatrix(set, rows, *columns);
  auto scaler = FeatureScaler::fit(names, raw);
  if (!scaler) return Status::badInput(std::string(kind_name) + " model: " + scaler.status().message());
  const std::vector<uint8_t> mirrored =
      cfg.mirror_deviations ? scaler->foldedDeviationFlags() : std::vector<uint8_t>{};
  auto selection = selectSvdd(scaler->apply(raw), scaler->nonnegativeFlags(), cfg.selection, mirrored);
  if (!selection) return Status::badInput(std::string(kind_name) + " model: " + selection.status().message());
  BoundaryModelEntry& e = out.entry;
  e.present = true;
  e.file = std::string(kind_name) + ".svm";
  e.scales = scaler->scales();
  e.samples_used = static_cast<int64_t>(rows.size());
  const SvddModel& m = *selection->model;
  e.gamma = m.params().gamma;
  e.nu = m.params().nu;
  e.radius_squared = m.radiusSquared();
  e.rho = m.rho();
  e.sum_coefficients = m.sumCoefficients();
  e.support_vectors = m.supportVectorCount();
  e.criterion_met = selection->criterion_met;
  // Recorded only where a feature was mirrored: [residual, step] has no folded deviation.
  e.mirror_deviations = std::find(mirrored.begin(), mirrored.end(), 1) != mirrored.end();
  e.warnings = selection->warnings;
  e.box_lower.assign(selection->box.lower.data(), selection->box.lower.data() + selection->box.lower.size());
  e.box_upper.assign(selection->box.upper.data(), selection->box.upper.data() + selection->box.upper.size());
  e.cv = selection->table;
  out.model = selection->model;
  out.report = std::string(kind_name) + " model [" + joinedText(names) + "] on " +
               std::to_string(rows.size()) + " of " + std::to_string(all.size()) + " samples:\n" +
               formatCvTable(*selection);
  return out;
}

/// A NaN or infinite feature anywhere in the terrain's samples is bad input, whether or not subsampling
/// would have drawn it: the file is broken.
Status checkFiniteFeatures(const SampleSet& set, int material) {
  for (size_t i = 0; i < set.samples.size(); ++i) {
    const Sample& s = set.samples[i];
    if (s.material != material) continue;
    for (size_t k = 0; k < s.features.size(); ++k)
      if (!std::isfinite(s.features[k]))
        return Status::badInput("sample " + std::to_string(i) + " (stamp " + std::to_string(s.stamp_ns) +
                                ", bin " + std::to_string(s.bin) + ") has a NaN or infinite feature '" +
                                kSampleFeatureNames[k] + "'");
  }
  return Status::ok();
}

}  // namespace

Status checkSingleScanFeatures(const BoundaryTrainingConfig& config) {
  const auto& f = config.single_scan_features;
  if (std::find(f.begin(), f.end(), "d") == f.end()) return Status::ok();
  return Status::badInput(
      "single_scan features list d: that model decides the beams whose d is not available (a cold start, a "
      "robot standing still), so it cannot use d");
}

Status checkSubsampleReachesMinimum(const BoundaryTrainingConfig& config) {
  if (config.subsample >= config.min_samples) return Status::ok();
  return Status::badInput("subsample " + std::to_string(config.subsample) + ": below min_samples (" +
                          std::to_string(config.min_samples) + ")");
}

Expected<TrainedBoundary> trainBoundary(const SampleSet& samples,
                                        const std::vector<std::string>& sample_files, const BoundaryKey& key,
                                        const BoundaryTrainingConfig& config) {
  if (Status s = checkSubsampleReachesMinimum(config); !s) return s;
  if (Status s = checkSingleScanFeatures(config); !s) return s;
  const auto& mats = samples.header.materials;
  const auto it = std::find(mats.begin(), mats.end(), key.terrain);
  if (it == mats.end())
    return Status::badInput("no samples of terrain '" + key.terrain +
                            "' (the samples hold: " + (mats.empty() ? "none" : joinedText(mats)) + ")");
  const int material = static_cast<int>(it - mats.begin());
  if (Status s = checkFiniteFeatures(samples, material); !s) return s;
  TrainedBoundary out;
  BoundaryManifest& m = out.manifest;
  m.key = key;
  m.beam_count = samples.header.beam_count;
  m.angle_min = samples.header.angle_min;
  m.angle_increment = samples.header.angle_increment;
  m.feature_config_hash = samples.header.feature_config_hash;
  m.calibration_hash = samples.header.calibration_hash;
  m.sample_files = sample_files;
  m.sources = samples.header.sources;
  for (const Sample& s : samples.samples) {
    if (s.material != material) continue;
    ++m.samples_total;
    m.samples_with_d += s.d_valid;
  }
  m.seed = config.selection.seed;
  m.subsample = config.subsample;
  m.created = utcNow();
  m.tool_version = TREAD_VERSION;
  for (BoundaryKind kind : kBoundaryKinds) {
    const auto& names = kind == BoundaryKind::Moving ? config.moving_features : config.single_scan_features;
    auto r = trainModel(samples, material, kind, names, config);
    if (!r) return r.status();
    m.entry(kind) = std::move(r->entry);
    (kind == BoundaryKind::Moving ? out.moving : out.single_scan) = r->model;
    if (!r->report.empty()) out.cv_report += r->report + "\n";
  }
  if (!m.moving.present && !m.single_scan.present)
    return Status::badInput("too few samples of terrain '" + key.terrain +
                            "' to train either model: moving " + m.moving.absent_reason + "; single_scan " +
                            m.single_scan.absent_reason);
  return out;
}

Status writeTrainedBoundary(const TrainedBoundary& boundary, const std::string& dir) {
  BoundaryManifest manifest = boundary.manifest;
  for (BoundaryKind kind : kBoundaryKinds) {
    BoundaryModelEntry& e = manifest.entry(kind);
    if (!e.present) continue;
    const std::string file = (std::filesystem::path(dir) / e.file).string();
    if (Status s = boundary.model(kind)->save(file); !s) return s;
    auto size_crc = fileSizeAndCrc(file);
    if (!size_crc) return size_crc.status();
    e.bytes = size_crc->first;
    e.crc32 = size_crc->second;
  }
  return writeBoundaryManifest((std::filesystem::path(dir) / "boundary.yaml").string(), manifest);
}

namespace {

/// A value that `values` holds more than once, if any.
std::optional<double> repeatedValue(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const auto it = std::adjacent_find(values.begin(), values.end());
  return it == values.end() ? std::nullopt : std::optional<double>(*it);
}

}  // namespace

Expected<BoundaryTrainingConfig> loadBoundaryTrainingConfig(const std::string& path,
                                                            BoundaryTrainingConfig c) {
  auto root = loadYamlFile(path);
  if (!root) return root.status();
  YamlMapReader r(*root, path);
  if (r.has("moving_features")) c.moving_features = r.getStrings("moving_features");
  if (r.has("single_scan_features")) c.single_scan_features = r.getStrings("single_scan_features");
  c.subsample = r.getInt("subsample", static_cast<int>(c.subsample), 100, 1000000);
  c.min_samples = r.getInt("min_samples", static_cast<int>(c.min_samples), 10, 1000000);
  YamlMapReader sel = r.childReader("selection");
  if (sel.has("gammas")) c.selection.gammas = sel.getDoubles("gammas", positiveRange(1e6));
  if (sel.has("nus")) c.selection.nus = sel.getDoubles("nus", ValueRange{0.0, 1.0, true});
  c.selection.folds = sel.getInt("folds", c.selection.folds, 2, 20);
  c.selection.min_acceptance =
      sel.getDouble("min_acceptance", c.selection.min_acceptance, closedRange(0.5, 1.0));
  c.selection.min_heldout =
      sel.getInt("min_heldout", static_cast<int>(c.selection.min_heldout), 0, 100000000);
  c.selection.volume_points = sel.getInt("volume_points", c.selection.volume_points, 1000, 100000000);
  c.selection.box_quantile = sel.getDouble("box_quantile", c.selection.box_quantile, closedRange(0.9, 1.0));
  c.selection.box_widen = sel.getDouble("box_widen", c.selection.box_widen, closedRange(0.0, 10.0));
  c.selection.threads = sel.getInt("threads", c.selection.threads, 1, 64);
  c.mirror_deviations = sel.getBool("mirror_deviations", c.mirror_deviations);
  if (Status s = sel.finish(); !s) return s;
  if (Status s = r.finish(); !s) return s;
  if (c.selection.gammas.empty() || c.selection.nus.empty())
    return Status::badInput(path + ": selection.gammas and selection.nus must not be empty");
  // A value twice would be one cell twice: trained twice, and two rows of the CV table both the chosen one.
  if (const auto g = repeatedValue(c.selection.gammas))
    return Status::badInput(path + ": selection.gammas lists " + messageText(*g) + " twice");
  if (const auto nu = repeatedValue(c.selection.nus))
    return Status::badInput(path + ": selection.nus lists " + messageText(*nu) + " twice");
  for (const auto* list : {&c.moving_features, &c.single_scan_features})
    if (auto cols = featureColumns(*list, "listed"); !cols)
      return Status::badInput(path + ": " + cols.status().message());
  if (Status s = checkSingleScanFeatures(c); !s) return Status::badInput(path + ": " + s.message());
  return c;
}

}  // namespace tread
