#pragma once
/// @file SvddBeamClassifier.hpp
/// Labels every beam with the stored SVDD boundary of the material under its hit point (SVDD paper, 3.3):
/// the `moving` model where d is available, `single_scan` elsewhere; the score is R^2 - F(z) (Eq. 8),
/// positive = traversable. A material without a boundary of its own never borrows another material's
/// silently (the paper's Fig. 11 failure): it is scored with the tightest stored boundary, marked at least
/// risky, counted and reported once. No grid fusion: that is the ObstacleGrid's job.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/runtime/BeamClassifier.hpp"
#include "tread/runtime/BeamSamples.hpp"
#include "tread/runtime/MaterialSource.hpp"
#include "tread/svdd/Boundary.hpp"

namespace tread {

/// Which stored model decides a beam. `Auto` is the runtime's rule; the other two score one model alone
/// (its beams only: a beam the forced model cannot decide is unknown), for the per-model accuracy figures.
enum class SvddModelChoice { Auto, MovingOnly, SingleScanOnly };

/// @return the choice named "auto", "moving" or "single_scan", or BadInput naming the value.
Expected<SvddModelChoice> parseSvddModelChoice(const std::string& name);

/// The boundaries of one run, indexed like the material source's names().
struct SvddBoundarySet {
  std::vector<std::optional<Boundary>> by_material;  ///< empty entry: the store holds none for it
  /// The tightest boundary the store holds for the robot and sensor (tightestBoundary()): used for
  /// materials without one and for hit points without a material. Required unless every material has one.
  std::optional<Boundary> fallback;
};

/// The SVDD beam classifier: per beam the boundary of the material under it, moving or single_scan (file
/// comment).
class SvddBeamClassifier : public BeamClassifier {
 public:
  /// Called once per material the first time it has to use the fallback (-1: hit points without material).
  using NoticeCallback = std::function<void(int material)>;

  /// @param boundaries per material, plus the fallback. @param material the run's material source; its
  ///   names() must match boundaries.by_material. @param choice which model decides (default: by d_valid).
  /// @param levels min_material_probability marks uncertain materials risky.
  /// @throw std::invalid_argument when the sizes differ, no material source is given, or a material
  ///   without a boundary has no fallback.
  SvddBeamClassifier(SvddBoundarySet boundaries, std::shared_ptr<const MaterialSource> material,
                     SvddModelChoice choice = SvddModelChoice::Auto, LevelParams levels = {});

  std::string method() const override { return "svdd"; }
  bool needsFeatures() const override { return true; }
  void classify(const ScanResult& scan, BeamDecisions& out) override;
  void setNoticeCallback(NoticeCallback callback) { notice_ = std::move(callback); }

  /// Beams scored with the fallback because their material has no boundary, per material index.
  const std::vector<int64_t>& borrowedBeams() const { return borrowed_; }
  /// Beams scored with the fallback because their hit point had no material.
  int64_t noMaterialBeams() const { return no_material_; }
  /// Beams on a material whose probability was below min_material_probability (marked at least risky).
  int64_t uncertainMaterialBeams() const { return uncertain_; }
  /// Beams decided by each model.
  int64_t movingDecisions() const { return moving_; }
  int64_t singleScanDecisions() const { return single_scan_; }

 private:
  /// The boundary for a material index (its own, else the fallback; nullptr when neither).
  const Boundary* boundaryFor(int material, bool& borrowed);
  void noteBorrowed(int material);

  SvddBoundarySet boundaries_;
  std::shared_ptr<const MaterialSource> material_;
  SvddModelChoice choice_;
  LevelParams levels_;
  NoticeCallback notice_;
  std::vector<int64_t> borrowed_;
  std::vector<uint8_t> noticed_;  ///< per material + 1 (index 0: no material)
  int64_t no_material_ = 0, uncertain_ = 0, moving_ = 0, single_scan_ = 0;
};

/// The far-field depth of a model, 2 rho / sum(a) = (1 + sum_ij beta_i beta_j K_ij) - R^2: how far below R^2
/// the score falls for a point far from every support vector. A negative score's normalised margin is
/// score / this (-1 as far outside as a beam can be).
double svddFarFieldDepth(const SvddModel& model);

/// The normalised margin of a score (doc/runtime.md, "Levels"): 0 on the boundary, -1 as far outside as a
/// beam can be (score / svddFarFieldDepth), +1 at the boundary's centre (score / SvddModel::centreDepth,
/// capped at 1). The two sides have their own scales: a wide kernel's inside is shallow against its outside,
/// so one scale would put every beam inside it within a few hundredths of the boundary.
double svddNormalisedMargin(const SvddModel& model, double score);

}  // namespace tread
