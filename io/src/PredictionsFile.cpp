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

Status writePredictions(const std::string& path, const Predictions& predictions) {
  BeamTableHeader header;
  header.kind = "predictions";
  header.beam_count = predictions.beam_count;
  header.columns = {{"label", BeamColumnType::U8}, {"score", BeamColumnType::F32}};
  if (predictions.has_sigma_h) header.columns.push_back({"sigma_h", BeamColumnType::F32});
  const int level_col = static_cast<int>(header.columns.size());
  if (predictions.has_level) header.columns.push_back({"level", BeamColumnType::U8});
  header.meta = predictions.meta;
  std::map<int64_t, int> seen;
  for (size_t k = 0; k < predictions.scans.size(); ++k) {
    const auto& s = predictions.scans[k];
    const std::string where =
        path + ": scan " + std::to_string(k) + " (stamp " + std::to_string(s.stamp_ns) + ")";
    if (static_cast<int>(s.label.size()) != predictions.beam_count ||
        static_cast<int>(s.score.size()) != predictions.beam_count)
      return Status::badInput(where + ": " + std::to_string(s.label.size()) + " labels and " +
                              std::to_string(s.score.size()) + " scores, expected " +
                              std::to_string(predictions.beam_count));
    if (predictions.has_sigma_h && static_cast<int>(s.sigma_h.size()) != predictions.beam_count)
      return Status::badInput(where + ": " + std::to_string(s.sigma_h.size()) + " sigma_h values, expected " +
                              std::to_string(predictions.beam_count));
    if (predictions.has_level && static_cast<int>(s.level.size()) != predictions.beam_count)
      return Status::badInput(where + ": " + std::to_string(s.level.size()) + " levels, expected " +
                              std::to_string(predictions.beam_count));
    for (size_t i = 0; i < s.label.size(); ++i)
      if (s.label[i] > kMaxLabel)
        return Status::badInput(where + ": beam " + std::to_string(i) + ": label " +
                                std::to_string(s.label[i]) + " is not 0, 1 or 2");
    for (size_t i = 0; predictions.has_level && i < s.level.size(); ++i)
      if (s.level[i] > kMaxLevel)
        return Status::badInput(where + ": beam " + std::to_string(i) + ": level " +
                                std::to_string(s.level[i]) + " is not 0, 1, 2 or 3");
    if (!seen.emplace(s.stamp_ns, static_cast<int>(k)).second)
      return Status::badInput(where + ": duplicate stamp");
  }
  auto writer = BeamTableWriter::create(path, header);
  if (!writer) return writer.status();
  BeamTableRecord record;
  record.columns.resize(header.columns.size());
  for (const auto& s : predictions.scans) {
    record.stamp_ns = s.stamp_ns;
    record.columns[0].assign(s.label.begin(), s.label.end());
    record.columns[1] = s.score;
    if (predictions.has_sigma_h) record.columns[2] = s.sigma_h;
    if (predictions.has_level)
      record.columns[static_cast<size_t>(level_col)].assign(s.level.begin(), s.level.end());
    if (Status st = writer->append(record); !st.isOk()) return st;
  }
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
    if (sigma_col >= 0) s.sigma_h = r.columns[static_cast<size_t>(sigma_col)];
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
