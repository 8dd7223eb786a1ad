#include "tread/io/PredictionsFile.hpp"

#include <cmath>

#include "tread/io/BeamTableFile.hpp"

namespace tread {
namespace {
constexpr uint8_t kMaxLabel = static_cast<uint8_t>(PredictedLabel::Unknown);
constexpr uint8_t kMaxLevel = static_cast<uint8_t>(TraversabilityLevel::Unknown);
}  // namespace

int Predictions::find(int64_t stamp_ns) const {
  auto it = by_stamp.find(stamp_ns);
  return it == by_stamp.end() ? -1 : it->second;
}

Expected<PredictionsFileWriter> PredictionsFileWriter::create(const std::string& path, int beam_count,
                                                              const std::map<std::string, std::string>& meta,
                                                              bool has_sigma_h, bool has_level) {
  if (beam_count < 1)
    return Status::badInput(path + ": predictions need at least one beam per scan, got " +
                            std::to_string(beam_count));
  BeamTableHeader header;
  header.kind = "predictions";
  header.beam_count = beam_count;
  header.columns = {{"label", BeamColumnType::U8}, {"score", BeamColumnType::F32}};
  if (has_sigma_h) header.columns.push_back({"sigma_h", BeamColumnType::F32});
  if (has_level) header.columns.push_back({"level", BeamColumnType::U8});
  header.meta = meta;
  auto writer = BeamTableWriter::create(path, header);
  if (!writer) return writer.status();
  PredictionsFileWriter w;
  w.path_ = path;
  w.beam_count_ = beam_count;
  w.has_sigma_h_ = has_sigma_h;
  w.has_level_ = has_level;
  w.writer_ = std::move(*writer);
  w.record_.columns.resize(header.columns.size());
  return w;
}

Status PredictionsFileWriter::append(const PredictionScan& s) {
  const std::string where =
      path_ + ": scan " + std::to_string(scans_) + " (stamp " + std::to_string(s.stamp_ns) + ")";
  const auto n = static_cast<size_t>(beam_count_);
  if (s.label.size() != n || s.score.size() != n)
    return Status::badInput(where + ": " + std::to_string(s.label.size()) + " labels and " +
                            std::to_string(s.score.size()) + " scores, expected " + std::to_string(n));
  if (has_sigma_h_ && s.sigma_h.size() != n)
    return Status::badInput(where + ": " + std::to_string(s.sigma_h.size()) + " sigma_h values, expected " +
                            std::to_string(n));
  if (has_level_ && s.level.size() != n)
    return Status::badInput(where + ": " + std::to_string(s.level.size()) + " levels, expected " +
                            std::to_string(n));
  for (size_t i = 0; i < n; ++i)
    if (s.label[i] > kMaxLabel)
      return Status::badInput(where + ": beam " + std::to_string(i) + ": label " +
                              std::to_string(s.label[i]) + " is not 0, 1 or 2");
  for (size_t i = 0; has_level_ && i < n; ++i)
    if (s.level[i] > kMaxLevel)
      return Status::badInput(where + ": beam " + std::to_string(i) + ": level " +
                              std::to_string(s.level[i]) + " is not 0, 1, 2 or 3");
  if (!stamps_.insert(s.stamp_ns).second) return Status::badInput(where + ": duplicate stamp");
  record_.stamp_ns = s.stamp_ns;
  record_.columns[0].assign(s.label.begin(), s.label.end());
  record_.columns[1] = s.score;
  if (has_sigma_h_) record_.columns[2] = s.sigma_h;
  if (has_level_) record_.columns.back().assign(s.level.begin(), s.level.end());
  if (Status st = writer_.append(record_); !st.isOk()) return st;
  ++scans_;
  return Status::ok();
}

Status PredictionsFileWriter::close() {
  return writer_.close();
}

Status writePredictions(const std::string& path, const Predictions& predictions) {
  auto writer = PredictionsFileWriter::create(path, predictions.beam_count, predictions.meta,
                                              predictions.has_sigma_h, predictions.has_level);
  if (!writer) return writer.status();
  for (const auto& s : predictions.scans)
    if (Status st = writer->append(s); !st.isOk()) return st;
  return writer->close();
}

Expected<Predictions> readPredictions(const std::string& path) {
  auto table = readBeamTable(path);
  if (!table) return table.status();
  const BeamTableHeader& h = table->header;
  if (h.kind != "predictions")
    return Status::badInput(path + ": beam table of kind '" + h.kind + "', expected 'predictions'");
  const int label_col = h.columnIndex("label");
  const int score_col = h.columnIndex("score");
  if (label_col < 0 || h.columns[static_cast<size_t>(label_col)].type != BeamColumnType::U8)
    return Status::badInput(path + ": no u8 column 'label'");
  if (score_col < 0 || h.columns[static_cast<size_t>(score_col)].type != BeamColumnType::F32)
    return Status::badInput(path + ": no f32 column 'score'");
  const int sigma_col = h.columnIndex("sigma_h");
  if (sigma_col >= 0 && h.columns[static_cast<size_t>(sigma_col)].type != BeamColumnType::F32)
    return Status::badInput(path + ": column 'sigma_h' is not f32");
  const int level_col = h.columnIndex("level");
  if (level_col >= 0 && h.columns[static_cast<size_t>(level_col)].type != BeamColumnType::U8)
    return Status::badInput(path + ": column 'level' is not u8");
  Predictions p;
  p.has_sigma_h = sigma_col >= 0;
  p.has_level = level_col >= 0;
  p.beam_count = h.beam_count;
  p.meta = h.meta;
  p.scans.resize(table->records.size());
  for (size_t k = 0; k < table->records.size(); ++k) {
    const auto& r = table->records[k];
    auto& s = p.scans[k];
    s.stamp_ns = r.stamp_ns;
    const auto& labels = r.columns[static_cast<size_t>(label_col)];
    s.label.resize(labels.size());
    for (size_t i = 0; i < labels.size(); ++i) {
      if (labels[i] > kMaxLabel)
        return Status::badInput(path + ": scan " + std::to_string(k) + " beam " + std::to_string(i) +
                                ": label " + std::to_string(static_cast<int>(labels[i])) +
                                " is not 0, 1 or 2");
      s.label[i] = static_cast<uint8_t>(labels[i]);
    }
    s.score = r.columns[static_cast<size_t>(score_col)];
    if (sigma_col >= 0) {
      s.sigma_h = r.columns[static_cast<size_t>(sigma_col)];
      // A standard deviation: not negative and not infinite; NaN where a beam has none.
      for (size_t i = 0; i < s.sigma_h.size(); ++i)
        if (s.sigma_h[i] < 0.0f || std::isinf(s.sigma_h[i]))
          return Status::badInput(path + ": scan " + std::to_string(k) + " beam " + std::to_string(i) +
                                  ": sigma_h " + std::to_string(s.sigma_h[i]) +
                                  " is no standard deviation (NaN where there is none)");
    }
    if (level_col >= 0) {
      const auto& levels = r.columns[static_cast<size_t>(level_col)];
      s.level.resize(levels.size());
      for (size_t i = 0; i < levels.size(); ++i) {
        if (!(levels[i] >= 0.0f && levels[i] <= kMaxLevel))
          return Status::badInput(path + ": scan " + std::to_string(k) + " beam " + std::to_string(i) +
                                  ": level " + std::to_string(levels[i]) + " is not 0, 1, 2 or 3");
        s.level[i] = static_cast<uint8_t>(levels[i]);
      }
    }
  }
  p.by_stamp = std::move(table->by_stamp);
  return p;
}

}  // namespace tread
