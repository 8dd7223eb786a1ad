#pragma once
/// @file ScanLineGround.hpp
/// The floor under one scan line as a robust straight line z = a + b y in the levelled base frame (y
/// lateral), and every beam's height above it: the height the grid's height test averages (doc/runtime.md,
/// "Height evidence"). The line follows what one scan shares across all its beams, an attitude error or a
/// cross slope, so that the heights left are nearly independent from beam to beam; a low box a few beams wide
/// barely moves it. The features' GP residual would not do: neighbouring beams' residuals correlate (0.4 at
/// one beam on the simulated hall), so averaging them gains little.

#include <span>
#include <vector>

#include "tread/core/BeamPoints.hpp"

namespace tread {

/// Parameters of the robust fit.
struct ScanLineGroundParams {
  double search_band = 0.05;  ///< [m] the first fit uses the beams within this of the support plane
  double trim_deviations =
      3.0;  ///< each refit keeps the beams within this many robust deviations of the line
  double min_deviation = 0.003;  ///< [m] floor on the robust deviation (a noiseless floor still keeps beams)
  int iterations = 3;            ///< refits after the first
  int min_beams = 10;            ///< fewer floor beams: no line, no heights for this scan
};

/// Fits one scan line's floor line and gives each beam's height above it (file comment).
class ScanLineGround {
 public:
  explicit ScanLineGround(ScanLineGroundParams params = {}) : params_(params) {}

  /// Fits the line to the scan's floor beams and writes every valid beam's height above it.
  /// @param heights receives one entry per beam: the height above the line [m], NaN for an invalid beam or
  ///   when no line could be fitted. @param floor_offsets empty, or one entry per beam: how high its floor
  ///   material reads (MaterialFloorOffsets); the line is fitted to the heights less these, so that it
  ///   follows the attitude and not the materials, and each height is the beam's own above it.
  /// @return whether a line was fitted.
  bool heightsAboveLine(const BeamPoints& points, std::vector<float>& heights,
                        std::span<const float> floor_offsets = {});

  double intercept() const { return a_; }  ///< a [m]
  double slope() const { return b_; }      ///< b [m per m of y]
  int beamsInFit() const { return used_; }

 private:
  /// Least squares z = a + b y over the beams whose |z - offset - (a + b y)| < band for the current line.
  bool refit(const BeamPoints& points, std::span<const float> offsets, double band);

  ScanLineGroundParams params_;
  double a_ = 0.0, b_ = 0.0;
  int used_ = 0;
  std::vector<float> deviations_;  ///< reused buffer
};

}  // namespace tread
