#pragma once
/// @file SvddBeamClassifier.hpp
/// Labels every beam with the stored SVDD boundary of the material under its hit point (SVDD paper, 3.3):
/// the `moving` model where d is available, `single_scan` elsewhere; the score is R^2 - F(z) (Eq. 8),
/// positive = traversable. No grid fusion: that is the obstacle grid's job.

#include <functional>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/runtime/BeamClassifier.hpp"
#include "tread/runtime/BeamSamples.hpp"
#include "tread/svdd/Boundary.hpp"

namespace tread {

/// Which stored model decides a beam. `Auto` is the runtime's rule; the other two score one model alone
/// (its beams only: a beam the forced model cannot decide is unknown), for the per-model accuracy figures.
enum class SvddModelChoice { Auto, MovingOnly, SingleScanOnly };

/// @return the choice named "auto", "moving" or "single_scan", or BadInput naming the value.
Expected<SvddModelChoice> parseSvddModelChoice(const std::string& name);

class SvddBeamClassifier : public BeamClassifier {
 public:
  /// @param boundaries one per material index (a material without a boundary is not allowed here: the
  ///   caller decides what unknown terrain gets). @param material the material index at a hit point (-1:
  ///   unknown); empty: always material 0. @param choice which model decides (default: by d_valid).
  SvddBeamClassifier(std::vector<Boundary> boundaries, MaterialSource material,
                     SvddModelChoice choice = SvddModelChoice::Auto);

  std::string method() const override { return "svdd"; }
  bool needsFeatures() const override { return true; }
  void classify(const ScanResult& scan, BeamDecisions& out) override;

  /// Beams whose hit point lay on no known material (labelled unknown), summed over the scans.
  int64_t unknownMaterialBeams() const { return unknown_material_; }
  /// Beams decided by each model.
  int64_t movingDecisions() const { return moving_; }
  int64_t singleScanDecisions() const { return single_scan_; }

 private:
  std::vector<Boundary> boundaries_;
  MaterialSource material_;
  SvddModelChoice choice_;
  int64_t unknown_material_ = 0, moving_ = 0, single_scan_ = 0;
};

}  // namespace tread
