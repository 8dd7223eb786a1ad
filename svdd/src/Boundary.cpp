#include "tread/svdd/Boundary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "tread/core/NumberText.hpp"
#include "tread/core/SensorModel.hpp"
#include "tread/io/SamplesFile.hpp"

namespace tread {

namespace fs = std::filesystem;

namespace {

/// The beam table must be the sensor's: a boundary trained on other bins scores the wrong beams.
Status checkBeamTable(const BoundaryManifest& m, const BoundaryExpectations& e, const std::string& file) {
  if (e.beam_count == 0) return Status::ok();
  if (BinTable{m.beam_count, m.angle_min, m.angle_increment}.sameAs(
          {e.beam_count, e.angle_min, e.angle_increment}))
    return Status::ok();
  // Nine significant digits: an increment that differs in the 8th digit must show as differing.
  return Status::badInput(file + ": the boundary was trained on a beam table of " +
                          std::to_string(m.beam_count) + " beams from " + messageText(m.angle_min) +
                          " rad by " + messageText(m.angle_increment) + " rad, the sensor has " +
                          std::to_string(e.beam_count) + " from " + messageText(e.angle_min) + " by " +
                          messageText(e.angle_increment) + " rad");
}

}  // namespace

int beamFeatureColumn(const std::string& name) {
  for (size_t i = 0; i < kSampleFeatureNames.size(); ++i)
    if (name == kSampleFeatureNames[i]) return static_cast<int>(i);
  return -1;
}

Expected<Boundary::Part> Boundary::loadPart(const std::string& dir, const BoundaryModelEntry& entry) {
  Part p;
  const std::string file = (fs::path(dir) / entry.file).string();
  if (entry.file.empty() || entry.file.find('/') != std::string::npos)
    return Status::badInput(dir + "/boundary.yaml: model file '" + entry.file +
                            "' must be a plain file name");
  auto size_crc = fileSizeAndCrc(file);
  if (!size_crc) return Status::badInput(file + ": the model file is missing or unreadable");
  if (size_crc->first != entry.bytes || size_crc->second != entry.crc32)
    return Status::badInput(file + ": truncated or corrupt (" + std::to_string(size_crc->first) +
                            " bytes, the manifest says " + std::to_string(entry.bytes) +
                            (size_crc->first == entry.bytes ? "; CRC-32 differs)" : ")"));
  auto scaler = FeatureScaler::fromScales(entry.scales);
  if (!scaler) return Status::badInput(dir + "/boundary.yaml: " + scaler.status().message());
  p.scaler = std::move(*scaler);
  for (const FeatureScale& s : entry.scales) p.columns.push_back(beamFeatureColumn(s.name));
  auto model = SvddModel::load(file, p.scaler.dimension());
  if (!model) return model.status();
  // The manifest's figures are the model's: a model file swapped or edited (its size and checksum made to
  // match) must not decide with another kernel than the one the manifest and its CV table describe.
  auto agrees = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
  };
  if (!agrees(model->params().gamma, entry.gamma) || !agrees(model->rho(), entry.rho) ||
      !agrees(model->radiusSquared(), entry.radius_squared))
    return Status::badInput(file + ": its gamma, rho or R^2 (" + messageText(model->params().gamma) + ", " +
                            messageText(model->rho()) + ", " + messageText(model->radiusSquared()) +
                            ") are not the manifest's (" + messageText(entry.gamma) + ", " +
                            messageText(entry.rho) + ", " + messageText(entry.radius_squared) + ")");
  if (model->supportVectorCount() != entry.support_vectors)
    return Status::badInput(file + ": holds " + std::to_string(model->supportVectorCount()) +
                            " support vectors, the manifest says " + std::to_string(entry.support_vectors));
  p.model = std::make_shared<const SvddModel>(std::move(*model));
  FeatureBox box;
  box.lower = Eigen::Map<const Eigen::VectorXd>(entry.box_lower.data(),
                                                static_cast<Eigen::Index>(entry.box_lower.size()));
  box.upper = Eigen::Map<const Eigen::VectorXd>(entry.box_upper.data(),
                                                static_cast<Eigen::Index>(entry.box_upper.size()));
  for (uint8_t nonneg : p.scaler.nonnegativeFlags()) box.lower_is_face.push_back(nonneg ? 0 : 1);
  p.table = std::make_shared<const DecisionTable>(DecisionTable::build(p.model, box));
  return p;
}

Expected<Boundary> Boundary::load(const std::string& version_dir, const BoundaryKey& key,
                                  const BoundaryExpectations& expect) {
  const std::string file = (fs::path(version_dir) / "boundary.yaml").string();
  auto manifest = readBoundaryManifest(file);
  if (!manifest) return manifest.status();
  if (!(manifest->key == key))
    return Status::badInput(file + ": holds the boundary of " + manifest->key.str() + ", not " + key.str());
  if (Status s = checkBeamTable(*manifest, expect, file); !s) return s;
  if (!expect.feature_config_hash.empty() && manifest->feature_config_hash != expect.feature_config_hash)
    return Status::badInput(
        file + ": trained with another feature configuration (hash " + manifest->feature_config_hash +
        ", this run's is " + expect.feature_config_hash +
        "): the features would not mean the same; use the features configuration it was trained "
        "with");
  if (manifest->calibration_hash != expect.calibration_hash && expect.warn)
    expect.warn(file + ": trained under another calibration (hash '" + manifest->calibration_hash +
                "', this run's is '" + expect.calibration_hash + "'); its scores may be shifted");
  Boundary b;
  b.manifest_ = std::move(*manifest);
  b.dir_ = version_dir;
  for (BoundaryKind kind : kBoundaryKinds) {
    const BoundaryModelEntry& entry = b.manifest_.entry(kind);
    if (!entry.present) continue;
    auto part = loadPart(version_dir, entry);
    if (!part) return part.status();
    (kind == BoundaryKind::Moving ? b.moving_ : b.single_scan_) = std::move(*part);
  }
  if (!b.has(BoundaryKind::Moving) && !b.has(BoundaryKind::SingleScan))
    return Status::badInput(file + ": holds no model");
  return b;
}

void Boundary::scaled(BoundaryKind kind, const BeamFeatureRow& beam, double* out) const {
  const Part& p = part(kind);
  double raw[kSampleFeatureNames.size()];
  for (size_t i = 0; i < p.columns.size(); ++i) raw[i] = beam[static_cast<size_t>(p.columns[i])];
  p.scaler.apply(raw, out);
}

double Boundary::score(BoundaryKind kind, const BeamFeatureRow& beam) const {
  double z[kSampleFeatureNames.size()];
  scaled(kind, beam, z);
  return part(kind).table->score(z);
}

}  // namespace tread
