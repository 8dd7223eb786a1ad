#include "tread/eval/EvalReport.hpp"

#include "tread/io/JsonWriter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <set>
#include <sstream>

namespace tread {
namespace {

constexpr size_t kLabelWidth = 30;
constexpr size_t kColumnWidth = 24;

std::string fixed(double v, int digits = 4) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string ratioCell(double v, int64_t num, int64_t den) {
  return fixed(v) + " (" + std::to_string(num) + "/" + std::to_string(den) + ")";
}

/// Recall with its count: kept / (traversable with a known prediction + lost points).
std::string recallCell(const Confusion& c) {
  return ratioCell(c.recall(), c.tp, c.tp + c.fn + c.lost_traversable);
}

/// Specificity with its count: detected / (obstacles with a known prediction + lost points).
std::string specificityCell(const Confusion& c) {
  return ratioCell(c.specificity(), c.tn, c.tn + c.fp + c.lost_obstacle);
}

/// What a traversable beam of by_surface hit: obstacle type 0 is the open floor.
std::string surfaceName(const TruthSet& truth, int type) {
  return type == 0 ? std::string("open floor") : truth.typeName(type);
}

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

std::string jsonString(const std::string& in) {
  return JsonWriter::quote(in);
}

std::string confusionJson(const Confusion& c) {
  std::ostringstream s;
  s << "{\"tp\": " << c.tp << ", \"fn\": " << c.fn << ", \"fp\": " << c.fp << ", \"tn\": " << c.tn
    << ", \"unknown_traversable\": " << c.unknown_traversable
    << ", \"unknown_obstacle\": " << c.unknown_obstacle << ", \"lost_traversable\": " << c.lost_traversable
    << ", \"lost_obstacle\": " << c.lost_obstacle << ", \"precision\": " << jsonNumber(c.precision())
    << ", \"recall\": " << jsonNumber(c.recall()) << ", \"specificity\": " << jsonNumber(c.specificity())
    << ", \"balanced_accuracy\": " << jsonNumber(c.balancedAccuracy())
    << ", \"coverage\": " << jsonNumber(c.coverage()) << "}";
  return s.str();
}

class Table {
 public:
  Table(size_t columns, size_t width) : columns_(columns), width_(width) {}
  void row(const std::string& label, const std::vector<std::string>& cells) {
    lines_.push_back({label, cells, false});
  }
  void heading(const std::string& h) { lines_.push_back({h, {}, true}); }
  /// The table, its label column as wide as the longest label needs (at least kLabelWidth).
  std::string str() const {
    size_t label_width = kLabelWidth;
    for (const auto& l : lines_)
      if (!l.heading) label_width = std::max(label_width, l.label.size() + 2);
    std::ostringstream out;
    for (const auto& l : lines_) {
      if (l.heading) {
        out << l.label << "\n";
        continue;
      }
      out << std::left << std::setw(static_cast<int>(label_width)) << l.label;
      for (const auto& c : l.cells) out << std::left << std::setw(static_cast<int>(width_)) << c;
      out << "\n";
    }
    return out.str();
  }
  size_t columns() const { return columns_; }

 private:
  struct Line {
    std::string label;
    std::vector<std::string> cells;
    bool heading = false;
  };
  size_t columns_;
  size_t width_;
  std::vector<Line> lines_;
};

}  // namespace

EvalReport::EvalReport(const TruthSet& truth, std::vector<EvalResult> results)
    : truth_(&truth), results_(std::move(results)) {}

std::string EvalReport::text() const {
  // Columns wide enough for the longest title (file names when methods repeat).
  size_t width = kColumnWidth;
  for (const auto& r : results_) width = std::max(width, r.name.size() + 2);
  Table t(results_.size(), width);
  auto each = [&](auto f) {
    std::vector<std::string> cells;
    for (const auto& r : results_) cells.push_back(f(r));
    return cells;
  };
  const std::string n_scans = std::to_string(truth_->scans.size()),
                    n_beams = std::to_string(truth_->beam_count);
  const std::string scans_are = !truth_->dataset        ? "scans"
                                : truth_->point_records ? "records of points"
                                                        : "scan lines";
  if (truth_->dataset)
    t.heading("truth: " + truth_->source + " (" + std::to_string(truth_->frame_files.size()) +
              " labelled frames, " + n_scans + " " + scans_are + " of " + n_beams +
              (truth_->point_records ? " points" : " bins") + "); positive class = traversable");
  else
    t.heading("truth: " + truth_->source + " (" + n_scans + " scans, " + n_beams +
              " beams); positive class = traversable");
  t.row("", each([](const EvalResult& r) { return r.name; }));
  if (truth_->dataset)
    t.row("labelled frames scored", each([](const EvalResult& r) { return std::to_string(r.frames); }));
  t.row(scans_are + " scored", each([](const EvalResult& r) { return std::to_string(r.scans); }));
  if (truth_->dataset)
    t.row("unlabelled " + scans_are + " (not scored)",
          each([](const EvalResult& r) { return std::to_string(r.unlabelled_scans); }));
  t.row("beams scored", each([](const EvalResult& r) { return std::to_string(r.pooled.scored()); }));
  t.row(truth_->dataset ? "beams ignored (unlabelled)" : "beams ignored (no return)",
        each([](const EvalResult& r) { return std::to_string(r.ignored_beams); }));
  t.row("coverage (known / scored)", each([](const EvalResult& r) {
          const auto& c = r.pooled;
          return ratioCell(c.coverage(), c.tp + c.fn + c.fp + c.tn, c.scored());
        }));
  t.row("precision TP/(TP+FP)", each([](const EvalResult& r) {
          const auto& c = r.pooled;
          return ratioCell(c.precision(), c.tp, c.tp + c.fp);
        }));
  // A dataset's labelled points that no beam carries count as errors (doc/eval.md).
  const std::string lost = truth_->dataset ? "+lost" : "";
  t.row("recall TP/(TP+FN" + lost + ")", each([](const EvalResult& r) { return recallCell(r.pooled); }));
  t.row("specificity TN/(TN+FP" + lost + ")",
        each([](const EvalResult& r) { return specificityCell(r.pooled); }));
  t.row("balanced accuracy", each([](const EvalResult& r) { return fixed(r.pooled.balancedAccuracy()); }));
  t.row("AUC (beams with a score)", each([](const EvalResult& r) {
          return r.roc ? fixed(r.roc->auc()) + " (" + std::to_string(r.scored_with_score) + ")"
                       : std::string("-");
        }));
  if (truth_->dataset)
    t.row("labelled points lost (errors)", each([](const EvalResult& r) {
            return std::to_string(r.pooled.lost_traversable) + " trav. / " +
                   std::to_string(r.pooled.lost_obstacle) + " obst.";
          }));
  if (truth_->labelled_off_the_lines > 0)
    t.row("labelled points on rings that are no scan line (not scored)",
          each([this](const EvalResult&) { return std::to_string(truth_->labelled_off_the_lines); }));
  t.heading("confusion (truth -> predicted traversable / obstacle / unknown)");
  t.row("  traversable", each([](const EvalResult& r) {
          const auto& c = r.pooled;
          return std::to_string(c.tp) + " / " + std::to_string(c.fn) + " / " +
                 std::to_string(c.unknown_traversable);
        }));
  t.row("  obstacle", each([](const EvalResult& r) {
          const auto& c = r.pooled;
          return std::to_string(c.fp) + " / " + std::to_string(c.tn) + " / " +
                 std::to_string(c.unknown_obstacle);
        }));
  t.heading("specificity by obstacle type (detected / obstacles with a known prediction)");
  std::set<int> types;
  for (const auto& r : results_)
    for (const auto& [ty, c] : r.by_type) types.insert(ty);
  for (int ty : types)
    t.row("  " + truth_->typeName(ty), each([&](const EvalResult& r) {
            auto it = r.by_type.find(ty);
            if (it == r.by_type.end()) return std::string("-");
            return specificityCell(it->second);
          }));
  std::set<int> surfaces;
  for (const auto& r : results_)
    for (const auto& [ty, c] : r.by_surface)
      if (ty != 0) surfaces.insert(ty);
  if (!surfaces.empty()) {  // only the simulator's truth names what a traversable beam hit
    t.heading("recall by surface hit (traversable beams kept / all, with a known prediction)");
    surfaces.insert(0);
    for (int ty : surfaces)
      t.row("  " + (ty == 0 ? "" : std::string("top of ")) + surfaceName(*truth_, ty),
            each([&](const EvalResult& r) {
              auto it = r.by_surface.find(ty);
              if (it == r.by_surface.end()) return std::string("-");
              return recallCell(it->second);
            }));
  }
  if (!truth_->material_names.empty()) {
    t.heading("recall by material hit (traversable beams kept / all, with a known prediction)");
    std::set<int> mats;
    for (const auto& r : results_)
      for (const auto& [m, c] : r.by_material) mats.insert(m);
    for (int m : mats) {
      auto nm = truth_->material_names.find(m);
      t.row("  " + (nm == truth_->material_names.end() ? "material " + std::to_string(m) : nm->second),
            each([&](const EvalResult& r) {
              auto it = r.by_material.find(m);
              if (it == r.by_material.end()) return std::string("-");
              return recallCell(it->second);
            }));
    }
  }
  t.heading("specificity by true obstacle height");
  const auto& bins = Evaluator::heightBins();
  for (size_t b = 0; b <= bins.size(); ++b) {
    bool any = false;
    for (const auto& r : results_) any = any || r.by_height[b].obstacles() > 0;
    if (!any) continue;
    t.row("  " + (b < bins.size() ? bins[b].name : std::string("height unknown")),
          each([&](const EvalResult& r) { return specificityCell(r.by_height[b]); }));
  }
  const auto& sbins = Evaluator::sigmaBins();
  bool any_sigma = false;
  for (const auto& r : results_) any_sigma = any_sigma || !r.by_sigma.empty();
  if (any_sigma) {
    t.heading("specificity by own obstacle height |h| / sigma_h (sigma_h = noise sigma x |d_z| of the beam)");
    for (size_t b = 0; b < sbins.size(); ++b)
      t.row("  " + sbins[b].name, each([&](const EvalResult& r) {
              if (r.by_sigma.empty()) return std::string("-");
              return specificityCell(r.by_sigma[b]);
            }));
  }
  return t.str();
}

std::string EvalReport::json() const {
  std::ostringstream s;
  s << "{\n  \"truth\": " << jsonString(truth_->source) << ",\n  \"truth_scans\": " << truth_->scans.size()
    << ",\n  \"beam_count\": " << truth_->beam_count << ",\n  \"positive_class\": \"traversable\",\n"
    << "  \"predictions\": [";
  const auto& bins = Evaluator::heightBins();
  for (size_t k = 0; k < results_.size(); ++k) {
    const EvalResult& r = results_[k];
    s << (k ? ",\n" : "\n") << "    {\"name\": " << jsonString(r.name)
      << ", \"file\": " << jsonString(r.pred_file) << ", \"scans\": " << r.scans
      << ", \"frames\": " << r.frames << ", \"unlabelled_scans\": " << r.unlabelled_scans
      << ", \"ignored_beams\": " << r.ignored_beams << ",\n     \"pooled\": " << confusionJson(r.pooled)
      << ",\n     \"auc\": " << (r.roc ? jsonNumber(r.roc->auc()) : "null")
      << ", \"scored_with_score\": " << r.scored_with_score << ",\n     \"by_type\": [";
    bool first = true;
    for (const auto& [ty, c] : r.by_type) {
      s << (first ? "\n" : ",\n") << "       {\"type\": " << ty
        << ", \"name\": " << jsonString(truth_->typeName(ty)) << ", \"confusion\": " << confusionJson(c)
        << "}";
      first = false;
    }
    s << "],\n     \"by_surface\": [";
    first = true;
    for (const auto& [ty, c] : r.by_surface) {
      s << (first ? "\n" : ",\n") << "       {\"type\": " << ty
        << ", \"name\": " << jsonString(surfaceName(*truth_, ty)) << ", \"confusion\": " << confusionJson(c)
        << "}";
      first = false;
    }
    s << "],\n     \"by_material\": [";
    first = true;
    for (const auto& [m, c] : r.by_material) {
      auto nm = truth_->material_names.find(m);
      s << (first ? "\n" : ",\n") << "       {\"material\": " << m << ", \"name\": "
        << jsonString(nm == truth_->material_names.end() ? "material " + std::to_string(m) : nm->second)
        << ", \"confusion\": " << confusionJson(c) << "}";
      first = false;
    }
    s << "],\n     \"by_height\": [";
    first = true;
    for (size_t b = 0; b <= bins.size(); ++b) {
      if (r.by_height[b].obstacles() == 0) continue;
      s << (first ? "\n" : ",\n")
        << "       {\"bin\": " << jsonString(b < bins.size() ? bins[b].name : std::string("height unknown"))
        << ", \"sign\": " << (b < bins.size() ? std::to_string(bins[b].sign) : "null")
        << ", \"lo\": " << (b < bins.size() ? jsonNumber(std::max(0.0, bins[b].lo)) : "null")
        << ", \"hi\": " << (b < bins.size() ? jsonNumber(bins[b].hi) : "null")
        << ", \"confusion\": " << confusionJson(r.by_height[b]) << "}";
      first = false;
    }
    s << "],\n     \"by_sigma\": [";
    const auto& sbins = Evaluator::sigmaBins();
    for (size_t b = 0; b < r.by_sigma.size(); ++b)
      s << (b ? ",\n" : "\n") << "       {\"bin\": " << jsonString(sbins[b].name)
        << ", \"lo\": " << jsonNumber(sbins[b].lo)
        << ", \"hi\": " << (std::isfinite(sbins[b].hi) ? jsonNumber(sbins[b].hi) : "null")
        << ", \"confusion\": " << confusionJson(r.by_sigma[b]) << "}";
    s << "]}";
  }
  s << "\n  ]\n}\n";
  return s.str();
}

}  // namespace tread
