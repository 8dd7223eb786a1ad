#pragma once
/// @file BoundaryPicker.hpp
/// Picking a boundary without a map (doc/svdd.md, "Picking a boundary without a map"): on a short drive, the
/// beams the robot later drove over (the footprint rule of `tread collect`) were traversable, so the stored
/// boundary of the terrain under the robot should accept them. Each stored terrain's boundary scores the same
/// footprint beams; the one that accepts the most fits best, and among those within noise of it the tighter
/// boundary wins, since a looser boundary accepts more of anything.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/io/SamplesFile.hpp"
#include "tread/runtime/BagReplay.hpp"
#include "tread/runtime/FootprintCollector.hpp"
#include "tread/runtime/ScanPipeline.hpp"
#include "tread/svdd/Boundary.hpp"

namespace tread {

/// Parameters of the pick.
struct BoundaryPickParams {
  /// Fewer footprint beams than this and the drive is too short to decide: at an acceptance of 0.98 the
  /// binomial standard error of 1,000 beams is 0.0044, so two boundaries must differ by about 1.3 points to
  /// be told apart; fewer beams resolve nothing the boundaries differ by.
  int64_t min_beams = 1000;
  /// Two acceptances p1, p2 are within noise when |p1 - p2| <= noise_se * sqrt(se1^2 + se2^2).
  double noise_se = 2.0;
};

/// Beams one model decided and how many of them it accepted (score >= 0: traversable).
struct AcceptanceCount {
  int64_t beams = 0;
  int64_t accepted = 0;
  /// accepted / beams (NaN without beams).
  double acceptance() const;
  /// The binomial standard error sqrt(p (1 - p) / n) (NaN without beams).
  double standardError() const;
};

/// How one stored terrain's boundary accepts the footprint beams.
struct TerrainFit {
  std::string terrain;
  AcceptanceCount moving;       ///< beams with d, scored by the `moving` model
  AcceptanceCount single_scan;  ///< beams without d (or every beam when there is no moving model)
  AcceptanceCount total;        ///< both: the runtime's rule (SvddBeamClassifier, SvddModelChoice::Auto)
  /// acceptedVolume() of the model kind the tightness is compared in (NaN when not comparable).
  double volume = std::numeric_limits<double>::quiet_NaN();
};

/// The outcome.
struct BoundaryPick {
  std::vector<TerrainFit> fits;  ///< one per boundary, in the order given
  int64_t footprint_beams = 0;   ///< beams the footprint covered
  /// Index into fits of the pick; nullopt when the drive is too short (footprint_beams < min_beams) or no
  /// boundary decided any beam.
  std::optional<size_t> pick;
  /// Indices into fits within noise of the highest acceptance (the highest included); the pick is the
  /// tightest of them.
  std::vector<size_t> within_noise;
  /// BoundaryKind compared for tightness among within_noise ("moving", "single_scan"; "" when not
  /// comparable: then the highest acceptance decides alone).
  std::string volume_kind;
  bool too_short = false;
};

/// Scores footprint beams against several boundaries of one robot and sensor and picks the best fit.
class BoundaryPicker {
 public:
  /// @param boundaries one per terrain (Boundary::load, same robot and sensor). @throw std::invalid_argument
  ///   for no boundary or params out of range (min_beams < 1, noise_se < 0 or not finite).
  explicit BoundaryPicker(std::vector<Boundary> boundaries, BoundaryPickParams params = {});

  /// Scores one footprint beam with every boundary: the `moving` model where d is available and the
  /// boundary has one, else `single_scan`; a boundary with neither model for it leaves the beam undecided.
  void addBeam(const BeamFeatureRow& features, bool d_valid);
  /// addBeam() of every sample.
  void addSamples(const std::vector<Sample>& samples);

  /// The acceptances so far and the pick.
  BoundaryPick result() const;

 private:
  std::vector<Boundary> boundaries_;
  BoundaryPickParams params_;
  std::vector<TerrainFit> fits_;
  int64_t beams_ = 0;
};

/// The footprint beams of a bag: what `tread collect --terrain` would collect from it.
struct FootprintDrive {
  std::vector<Sample> samples;  ///< sorted by (stamp, bin); material 0, source 0
  FootprintCollectorStats stats;
};

/// Replays a bag through `pipeline` and collects, with FootprintCollector, the beams the footprint later
/// covers (odometry poses at PoseTrack::distanceAt, as `tread collect`).
/// @return BadInput naming the bag when it has no odometry topic or messages, or the robot never moves (less
///   than 0.05 m driven), or what the replay returns.
Expected<FootprintDrive> collectFootprintBeams(BagReplay& replay, ScanPipeline& pipeline,
                                               const FootprintCollectorConfig& config);

}  // namespace tread
