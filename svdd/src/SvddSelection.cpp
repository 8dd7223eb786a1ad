#include "tread/svdd/SvddSelection.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <numeric>
#include <random>
#include <thread>

namespace tread {

namespace {

/// Face points are this fraction of the volume points (at least kMinFacePoints), spread over the faces.
constexpr int kFacePointDivisor = 10;
constexpr int kMinFacePoints = 1000;
/// Two volumes closer than this many combined standard errors are a tie.
constexpr double kTieSigmas = 2.0;

using RowMatrix = Eigen::MatrixXd;

/// Uniform in [0, 1) from the top 53 bits: the same numbers on every standard library.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Runs fn(0 .. tasks-1) on up to `threads` std::threads; results go to per-task slots, so the outcome does
/// not depend on which thread ran what.
void runParallel(int tasks, int threads, const std::function<void(int)>& fn) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (int t = next++; t < tasks; t = next++) {
      try {
        fn(t);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const int n = std::clamp(threads, 1, std::max(1, tasks));
  std::vector<std::thread> pool;
  for (int i = 1; i < n; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

Status validate(const RowMatrix& scaled, const std::vector<uint8_t>& nonnegative,
                const std::vector<uint8_t>& mirrored, const SvddSelectionConfig& c) {
  if (c.gammas.empty() || c.nus.empty()) return Status::badInput("the (gamma, nu) grid is empty");
  for (double g : c.gammas)
    if (!std::isfinite(g) || !(g > 0.0))
      return Status::badInput("grid gamma " + std::to_string(g) + " is not > 0");
  for (double nu : c.nus)
    if (!(nu > 0.0 && nu <= 1.0))
      return Status::badInput("grid nu " + std::to_string(nu) + " is outside (0, 1]");
  if (c.folds < 2) return Status::badInput("need at least 2 folds, got " + std::to_string(c.folds));
  if (scaled.rows() < 2 * static_cast<Eigen::Index>(c.folds))
    return Status::badInput(std::to_string(scaled.rows()) + " samples are fewer than 2 per fold for " +
                            std::to_string(c.folds) + " folds");
  if (scaled.cols() < 1) return Status::badInput("samples have no features");
  if (!scaled.allFinite()) return Status::badInput("a sample is NaN or infinite");
  if (nonnegative.size() != static_cast<size_t>(scaled.cols()))
    return Status::badInput(std::to_string(nonnegative.size()) + " nonnegative flags for " +
                            std::to_string(scaled.cols()) + " features");
  if (!mirrored.empty() && mirrored.size() != nonnegative.size())
    return Status::badInput(std::to_string(mirrored.size()) + " mirrored flags for " +
                            std::to_string(scaled.cols()) + " features");
  for (size_t k = 0; k < mirrored.size(); ++k)
    if (mirrored[k] && !nonnegative[k])
      return Status::badInput("feature " + std::to_string(k) + " is mirrored but not nonnegative");
  if (c.volume_points < 1) return Status::badInput("volume_points must be >= 1");
  return Status::ok();
}

/// Fold k holds rows [begin(k), begin(k + 1)): contiguous blocks in time order.
Eigen::Index foldBegin(Eigen::Index rows, int folds, int k) {
  return rows * k / folds;
}

RowMatrix withoutRows(const RowMatrix& m, Eigen::Index begin, Eigen::Index end) {
  RowMatrix out(m.rows() - (end - begin), m.cols());
  out.topRows(begin) = m.topRows(begin);
  out.bottomRows(m.rows() - end) = m.bottomRows(m.rows() - end);
  return out;
}

int64_t countAccepted(const SvddModel& model, const RowMatrix& rows) {
  Eigen::VectorXd s;
  model.scoreRows(rows, s);
  return (s.array() >= 0.0).count();
}

/// The seeded Monte-Carlo points: uniform in the box, and uniform on each face (one coordinate at its face).
struct BoxPoints {
  RowMatrix inside, faces;
};

BoxPoints samplePoints(const FeatureBox& box, int volume_points, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int dims = box.dimension();
  BoxPoints p;
  p.inside.resize(volume_points, dims);
  for (int i = 0; i < volume_points; ++i)
    for (int k = 0; k < dims; ++k)
      p.inside(i, k) = box.lower(k) + uniform01(rng) * (box.upper(k) - box.lower(k));
  std::vector<std::pair<int, double>> faces;  // (dimension, fixed value)
  for (int k = 0; k < dims; ++k) {
    if (box.lower_is_face[static_cast<size_t>(k)]) faces.emplace_back(k, box.lower(k));
    faces.emplace_back(k, box.upper(k));
  }
  const int per_face =
      std::max(kMinFacePoints, volume_points / kFacePointDivisor) / static_cast<int>(faces.size()) + 1;
  p.faces.resize(per_face * static_cast<Eigen::Index>(faces.size()), dims);
  Eigen::Index row = 0;
  for (const auto& [dim, value] : faces)
    for (int i = 0; i < per_face; ++i, ++row)
      for (int k = 0; k < dims; ++k)
        p.faces(row, k) = k == dim ? value : box.lower(k) + uniform01(rng) * (box.upper(k) - box.lower(k));
  return p;
}

/// Accepted fraction of the box and its binomial standard error; accepts_face from the face points.
void measureVolume(const SvddModel& model, const BoxPoints& points, SvddCvCell& cell) {
  cell.accepts_face = countAccepted(model, points.faces) > 0;
  if (cell.accepts_face) return;  // rejected anyway; its volume would only cost time
  const double n = static_cast<double>(points.inside.rows());
  const double p = static_cast<double>(countAccepted(model, points.inside)) / n;
  cell.volume = p;
  cell.volume_se = std::sqrt(p * (1.0 - p) / n);
}

/// Smallest volume among the eligible cells; within kTieSigmas combined SE of it, the smaller gamma (a
/// smoother boundary), then the smaller volume. -1 when none is eligible.
int chooseEligible(const std::vector<SvddCvCell>& table) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(table.size()); ++i)
    if (table[i].eligible && (best < 0 || table[i].volume < table[best].volume)) best = i;
  if (best < 0) return best;
  int chosen = best;
  for (int i = 0; i < static_cast<int>(table.size()); ++i) {
    const auto& c = table[i];
    if (!c.eligible) continue;
    const double se = std::hypot(c.volume_se, table[best].volume_se);
    if (std::abs(c.volume - table[best].volume) > kTieSigmas * se) continue;
    const auto& cur = table[chosen];
    if (c.gamma < cur.gamma || (c.gamma == cur.gamma && c.volume < cur.volume)) chosen = i;
  }
  return chosen;
}

std::string formatFixed(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

/// Whether a cell that has rejected `rejected` held-out samples can still reach min_acceptance over all rows.
bool canStillPass(int64_t rejected, Eigen::Index rows, double min_acceptance) {
  return static_cast<double>(rows - rejected) / static_cast<double>(rows) >= min_acceptance;
}

/// The rows the models are trained on: `scaled`, with every odd row's `mirrored` coordinates (the folded
/// deviations; selectSvdd's comment says why) negated. Odd rows, so every contiguous fold keeps half of its
/// rows on each side.
RowMatrix mirroredRows(const RowMatrix& scaled, const std::vector<uint8_t>& mirrored) {
  RowMatrix rows = scaled;
  for (Eigen::Index i = 1; i < rows.rows(); i += 2)
    for (Eigen::Index k = 0; k < rows.cols(); ++k)
      if (mirrored[static_cast<size_t>(k)]) rows(i, k) = -rows(i, k);
  return rows;
}

/// The rows to score and the rows to train on: the same rows, the second possibly mirrored.
struct SelectionRows {
  const RowMatrix& scored;
  const RowMatrix& trained;
};

/// Runs the folds of one cell from cell.folds_evaluated on, in order; with stop_early, stops as soon as the
/// cell can no longer pass (a cell of 5000 rows may reject 15: a wide miss shows in the first fold).
/// Sequential per cell, so the outcome does not depend on the threads. Returns a libsvm failure, or "".
std::string runFolds(const SelectionRows& data, const SvddSelectionConfig& config, SvddCvCell& cell,
                     bool stop_early) {
  const Eigen::Index rows = data.scored.rows();
  for (int k = cell.folds_evaluated; k < config.folds; ++k) {
    if (stop_early && !canStillPass(cell.heldout - cell.accepted, rows, config.min_acceptance)) break;
    const Eigen::Index b = foldBegin(rows, config.folds, k), e = foldBegin(rows, config.folds, k + 1);
    auto model = SvddModel::train(withoutRows(data.trained, b, e), {cell.gamma, cell.nu});
    if (!model) return model.status().message();
    cell.accepted += countAccepted(*model, data.scored.middleRows(b, e - b));
    cell.heldout += e - b;
    cell.folds_evaluated = k + 1;
  }
  cell.acceptance =
      cell.heldout > 0 ? static_cast<double>(cell.accepted) / static_cast<double>(cell.heldout) : 0.0;
  return {};
}

/// Held-out acceptance of every cell, in parallel over the cells.
std::vector<std::string> crossValidate(const SelectionRows& data, const SvddSelectionConfig& config,
                                       std::vector<SvddCvCell>& table, bool stop_early) {
  std::vector<std::string> failures(table.size());
  runParallel(static_cast<int>(table.size()), config.threads, [&](int c) {
    failures[static_cast<size_t>(c)] = runFolds(data, config, table[static_cast<size_t>(c)], stop_early);
  });
  std::vector<std::string> warnings;
  for (size_t c = 0; c < table.size(); ++c)
    if (!failures[c].empty())
      warnings.push_back("gamma " + formatFixed("%g", table[c].gamma) + ", nu " +
                         formatFixed("%g", table[c].nu) + ": training failed: " + failures[c]);
  return warnings;
}

using SharedModels = std::vector<std::shared_ptr<const SvddModel>>;

/// Indices of the cells whose held-out acceptance passed over all folds.
std::vector<int> passingCells(const std::vector<SvddCvCell>& table, const SvddSelectionConfig& config) {
  std::vector<int> passing;
  for (int i = 0; i < static_cast<int>(table.size()); ++i) {
    const auto& c = table[static_cast<size_t>(i)];
    if (c.folds_evaluated == config.folds && c.acceptance >= config.min_acceptance) passing.push_back(i);
  }
  return passing;
}

/// Trains cell `index` on all rows and measures it, unless it already has its model; false with a warning
/// when libsvm fails.
bool trainAndMeasure(const RowMatrix& trained, const BoxPoints& points, size_t index, SharedModels& models,
                     SvddSelection& sel, std::string& failure) {
  if (models[index]) return true;
  auto& cell = sel.table[index];
  auto model = SvddModel::train(trained, {cell.gamma, cell.nu});
  if (!model) {
    failure = model.status().message();
    return false;
  }
  cell.support_vectors = model->supportVectorCount();
  measureVolume(*model, points, cell);
  models[index] = std::make_shared<const SvddModel>(std::move(*model));
  return true;
}

/// The all-rows model and the volume of each passing cell, in parallel over the cells; the other cells would
/// be discarded anyway, so they get neither.
SharedModels measurePassing(const RowMatrix& trained, const SvddSelectionConfig& config,
                            const BoxPoints& points, const std::vector<int>& passing, bool enough_heldout,
                            SvddSelection& sel) {
  SharedModels models(sel.table.size());
  std::vector<std::string> failures(passing.size());
  runParallel(static_cast<int>(passing.size()), config.threads, [&](int t) {
    const auto index = static_cast<size_t>(passing[static_cast<size_t>(t)]);
    if (!trainAndMeasure(trained, points, index, models, sel, failures[static_cast<size_t>(t)])) return;
    auto& cell = sel.table[index];
    cell.eligible = !cell.accepts_face && enough_heldout;
  });
  for (const auto& f : failures)
    if (!f.empty()) sel.warnings.push_back("training on all rows failed: " + f);
  return models;
}

/// The fallback's warning: which cell it took and why none met the criterion.
void warnFallback(const SvddSelectionConfig& config, const SvddCvCell& c, int unbounded, bool bounded,
                  SvddSelection& sel) {
  std::string why;
  if (!bounded)
    why = " (every cell accepts points on the box's faces)";
  else if (unbounded > 0)
    why =
        " (" + std::to_string(unbounded) + " cell(s) of higher acceptance accept points on the box's faces)";
  sel.warnings.push_back("no (gamma, nu) cell met the criterion (held-out acceptance >= " +
                         formatFixed("%.4f", config.min_acceptance) + ", bounded in the box, held-out >= " +
                         std::to_string(config.min_heldout) + "); took the highest acceptance " +
                         (bounded ? "of a bounded boundary " : "") + formatFixed("%.4f", c.acceptance) +
                         " at gamma " + formatFixed("%g", c.gamma) + ", nu " + formatFixed("%g", c.nu) + why);
}

/// When no cell is eligible: the highest held-out acceptance among the cells whose all-rows model is bounded
/// in the box. A model that accepts a point on a face of the box is unbounded in practice and is rejected as
/// a candidate (doc/svdd.md, "Choosing gamma and nu"), in the fallback too: on a drive whose folds differ,
/// the widest kernel has the highest acceptance and may reach past the faces, which would accept every large
/// feature value on that side. The cells are trained in decreasing acceptance (ties in table order: the
/// smaller gamma, then the smaller nu) until one is bounded, one at a time, so that which cells were trained
/// (and the table that shows them) does not depend on the thread count; usually the first or second is.
/// When every cell reaches a face, the highest acceptance. The warning says which. -1 when libsvm failed on
/// every cell (`failure` says how).
int chooseFallback(const RowMatrix& trained, const SvddSelectionConfig& config, const BoxPoints& points,
                   SharedModels& models, SvddSelection& sel, std::string& failure) {
  std::vector<int> order(sel.table.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return sel.table[static_cast<size_t>(a)].acceptance > sel.table[static_cast<size_t>(b)].acceptance;
  });
  int first_trained = -1, unbounded = 0;
  for (int index : order) {
    const auto i = static_cast<size_t>(index);
    if (!trainAndMeasure(trained, points, i, models, sel, failure)) {
      sel.warnings.push_back("training on all rows failed: " + failure);
      continue;
    }
    if (first_trained < 0) first_trained = index;
    if (!sel.table[i].accepts_face) {
      warnFallback(config, sel.table[i], unbounded, true, sel);
      return index;
    }
    ++unbounded;
  }
  if (first_trained >= 0)
    warnFallback(config, sel.table[static_cast<size_t>(first_trained)], unbounded, false, sel);
  return first_trained;
}

}  // namespace

Expected<SvddSelection> selectSvdd(const Eigen::MatrixXd& scaled, const std::vector<uint8_t>& nonnegative,
                                   const SvddSelectionConfig& config, const std::vector<uint8_t>& mirrored) {
  if (Status s = validate(scaled, nonnegative, mirrored, config); !s) return s;
  SvddSelection sel;
  sel.box = FeatureBox::fromSamples(scaled, nonnegative, config.box_quantile, config.box_widen);
  for (double g : config.gammas)
    for (double nu : config.nus) sel.table.push_back(SvddCvCell{.gamma = g, .nu = nu});
  // Without a mirrored feature the models train on the rows as given: no copy.
  const bool any_mirrored = std::find(mirrored.begin(), mirrored.end(), 1) != mirrored.end();
  const RowMatrix mirrored_copy = any_mirrored ? mirroredRows(scaled, mirrored) : RowMatrix();
  const RowMatrix& trained = any_mirrored ? mirrored_copy : scaled;
  const SelectionRows data{scaled, trained};
  sel.warnings = crossValidate(data, config, sel.table, true);
  const bool enough_heldout = scaled.rows() >= config.min_heldout;
  if (!enough_heldout)
    sel.warnings.push_back("held-out count " + std::to_string(scaled.rows()) + " is below min_heldout " +
                           std::to_string(config.min_heldout) + ": no cell can be eligible");
  const std::vector<int> passing = passingCells(sel.table, config);
  if (passing.empty()) {
    // The fallback compares acceptances: finish the folds the early stop skipped.
    const auto more = crossValidate(data, config, sel.table, false);
    sel.warnings.insert(sel.warnings.end(), more.begin(), more.end());
  }
  const BoxPoints points = samplePoints(sel.box, config.volume_points, config.seed);
  SharedModels models = measurePassing(trained, config, points, passing, enough_heldout, sel);

  const int eligible = chooseEligible(sel.table);
  sel.criterion_met = eligible >= 0;
  std::string failure;
  const int chosen_cell =
      sel.criterion_met ? eligible : chooseFallback(trained, config, points, models, sel, failure);
  if (chosen_cell < 0) return Status::badInput("libsvm trained no (gamma, nu) cell on all rows: " + failure);
  const auto chosen = static_cast<size_t>(chosen_cell);
  sel.model = models[chosen];
  sel.chosen = sel.table[chosen];
  return sel;
}

std::string formatCvTable(const SvddSelection& selection) {
  return formatCvTable(selection.table, selection.chosen.gamma, selection.chosen.nu);
}

std::string formatCvTable(const std::vector<SvddCvCell>& table, double chosen_gamma, double chosen_nu) {
  std::string out =
      "     gamma        nu  acceptance  held-out  folds          volume +- se  face   SVs  eligible\n";
  for (const auto& c : table) {
    const bool is_chosen = c.gamma == chosen_gamma && c.nu == chosen_nu;
    // A cell whose folds already missed the acceptance is never trained on all samples: no volume, face or
    // support vectors to show.
    const bool trained = c.support_vectors > 0;
    char volume[40] = "             -        ";
    if (trained) std::snprintf(volume, sizeof volume, "%10.5f +- %7.5f", c.volume, c.volume_se);
    char svs[16] = "   -";
    if (trained) std::snprintf(svs, sizeof svs, "%4d", c.support_vectors);
    char line[200];
    std::snprintf(line, sizeof line, "%10.4g %9.4g  %10.5f  %8lld  %5d  %s  %4s  %s  %8s%s\n", c.gamma, c.nu,
                  c.acceptance, static_cast<long long>(c.heldout), c.folds_evaluated, volume,
                  c.accepts_face ? "yes" : (trained ? "no" : "-"), svs, c.eligible ? "yes" : "no",
                  is_chosen ? "  <- chosen" : "");
    out += line;
  }
  return out;
}

}  // namespace tread
