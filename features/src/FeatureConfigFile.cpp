#include "tread/features/FeatureConfigFile.hpp"

#include "tread/io/ContentHash.hpp"

#include <sstream>
#include <string>

#include "tread/io/AtomicFile.hpp"
#include "tread/yaml/YamlMapReader.hpp"

namespace tread {

namespace {

// Accepted ranges (doc/descriptions.md, "features.yaml and baseline.yaml"): plausibility bounds, so that a
// typo (a length in mm, a sign slip, 1e300) is refused on load rather than stalling or poisoning the GP.
constexpr int kMaxCount = 100000;                     // points, entries, pushes between recomputations
constexpr double kMaxSigma = 1.0;                     // noise floors [m]
constexpr double kMaxSlope = 1.5;                     // [rad], 86 deg
constexpr const char* kWheelRadius = "wheel_radius";  // step.radius: the robot's wheel radius

const char* isolatedStepName(IsolatedStep s) {
  return s == IsolatedStep::Zero ? "zero" : "nearest";
}

}  // namespace

Expected<FeatureConfig> loadFeatureConfig(const std::string& path) {
  auto node = loadYamlFile(path);
  if (!node) return node.status();
  FeatureConfig c;
  YamlMapReader root(*node, path);
  if (!root.status().isOk()) return root.status();
  {
    auto r = root.childReader("window");
    c.window.size = r.getInt("size", c.window.size, 2, 10000);
    c.window.min_entries = r.getInt("min_entries", c.window.min_entries, 2, 10000);
    c.window.advance_distance =
        r.getDouble("advance_distance", c.window.advance_distance, closedRange(0.0, 10.0));
    c.window.sigma_floor = r.getDouble("sigma_floor", c.window.sigma_floor, positiveRange(kMaxSigma));
    c.window.recompute_every = r.getInt("recompute_every", c.window.recompute_every, 1, 1000000);
    if (c.window.min_entries > c.window.size) r.fail("min_entries", "must not exceed size");
    if (Status s = r.finish(); !s) return s;
  }
  {
    auto r = root.childReader("segmentation");
    c.segmentation.tolerance = r.getDouble("tolerance", c.segmentation.tolerance, positiveRange(1.0));
    c.segmentation.max_gap = r.getDouble("max_gap", c.segmentation.max_gap, positiveRange(100.0));
    c.segmentation.min_points = r.getInt("min_points", c.segmentation.min_points, 2, kMaxCount);
    if (Status s = r.finish(); !s) return s;
  }
  {
    auto r = root.childReader("ground");
    c.ground.max_slope = r.getDouble("max_slope", c.ground.max_slope, closedRange(0.0, kMaxSlope));
    c.ground.expected_height =
        r.getDouble("expected_height", c.ground.expected_height, closedRange(-10.0, 10.0));
    c.ground.height_tolerance =
        r.getDouble("height_tolerance", c.ground.height_tolerance, closedRange(0.0, 10.0));
    c.ground.min_length = r.getDouble("min_length", c.ground.min_length, closedRange(0.0, 100.0));
    c.ground.min_points = r.getInt("min_points", c.ground.min_points, 1, kMaxCount);
    if (Status s = r.finish(); !s) return s;
  }
  {
    auto r = root.childReader("gp");
    c.gp.hyper.signal_sigma = r.getDouble("signal_sigma", c.gp.hyper.signal_sigma, positiveRange(10.0));
    c.gp.hyper.length_scale = r.getDouble("length_scale", c.gp.hyper.length_scale, positiveRange(100.0));
    c.gp.hyper.noise_sigma = r.getDouble("noise_sigma", c.gp.hyper.noise_sigma, positiveRange(kMaxSigma));
    const std::string prior = r.getChoice("prior", "auto", {"auto", "constant", "plane"});
    c.gp.prior = prior == "plane"      ? SurfacePrior::Plane
                 : prior == "constant" ? SurfacePrior::Constant
                                       : SurfacePrior::Auto;
    c.gp.one_sided = r.getBool("one_sided", c.gp.one_sided);
    c.gp.beam_noise = r.getBool("beam_noise", c.gp.beam_noise);
    c.gp.guard_radius = r.getDouble("guard_radius", c.gp.guard_radius, positiveRange(100.0));
    c.gp.guard_blocks = r.getInt("guard_blocks", c.gp.guard_blocks, 1, 1000);
    c.gp.window_length = r.getDouble("window_length", c.gp.window_length, positiveRange(1000.0));
    c.gp.inducing_spacing = r.getDouble("inducing_spacing", c.gp.inducing_spacing, positiveRange(100.0));
    c.gp.min_ground_points = r.getInt("min_ground_points", c.gp.min_ground_points, 1, kMaxCount);
    c.gp.residual_sigma_floor =
        r.getDouble("residual_sigma_floor", c.gp.residual_sigma_floor, positiveRange(kMaxSigma));
    if (!(c.gp.window_length > c.gp.guard_radius)) r.fail("window_length", "must exceed guard_radius");
    if (Status s = r.finish(); !s) return s;
  }
  {
    auto r = root.childReader("step");
    // A number [m], or the word wheel_radius (the robot's, applyRobotToFeatureConfig).
    if (const YAML::Node value = r.child("radius")) {
      if (value.IsScalar() && value.Scalar() == kWheelRadius) {
        c.step.wheel_radius = true;
      } else if (double v = 0.0; value.IsScalar() && YAML::convert<double>::decode(value, v)) {
        c.step.radius = r.getDouble("radius", c.step.radius, closedRange(0.0, 100.0));
        c.step.wheel_radius = false;
      } else {
        r.fail("radius", std::string("must be a number [m] or ") + kWheelRadius);
      }
    }
    const std::string isolated =
        r.getChoice("isolated", isolatedStepName(c.step.isolated), {"nearest", "zero"});
    c.step.isolated = isolated == "zero" ? IsolatedStep::Zero : IsolatedStep::Nearest;
    if (Status s = r.finish(); !s) return s;
  }
  if (Status s = root.finish(); !s) return s;
  return c;
}

std::string formatFeatureConfig(const FeatureConfig& c) {
  const char* prior = c.gp.prior == SurfacePrior::Plane      ? "plane"
                      : c.gp.prior == SurfacePrior::Constant ? "constant"
                                                             : "auto";
  std::ostringstream o;
  o.precision(9);
  o << "# tread per-beam feature parameters (doc/features.md; features/config/features.yaml documents each "
       "key)\n"
    << "window:\n"
    << "  size: " << c.window.size << "\n"
    << "  min_entries: " << c.window.min_entries << "\n"
    << "  advance_distance: " << c.window.advance_distance << "\n"
    << "  sigma_floor: " << c.window.sigma_floor << "\n"
    << "  recompute_every: " << c.window.recompute_every << "\n"
    << "segmentation:\n"
    << "  tolerance: " << c.segmentation.tolerance << "\n"
    << "  max_gap: " << c.segmentation.max_gap << "\n"
    << "  min_points: " << c.segmentation.min_points << "\n"
    << "ground:\n"
    << "  max_slope: " << c.ground.max_slope << "\n"
    << "  expected_height: " << c.ground.expected_height << "\n"
    << "  height_tolerance: " << c.ground.height_tolerance << "\n"
    << "  min_length: " << c.ground.min_length << "\n"
    << "  min_points: " << c.ground.min_points << "\n"
    << "gp:\n"
    << "  signal_sigma: " << c.gp.hyper.signal_sigma << "\n"
    << "  length_scale: " << c.gp.hyper.length_scale << "\n"
    << "  noise_sigma: " << c.gp.hyper.noise_sigma << "\n"
    << "  prior: " << prior << "\n"
    << "  one_sided: " << (c.gp.one_sided ? "true" : "false") << "\n"
    << "  beam_noise: " << (c.gp.beam_noise ? "true" : "false") << "\n"
    << "  guard_radius: " << c.gp.guard_radius << "\n"
    << "  guard_blocks: " << c.gp.guard_blocks << "\n"
    << "  window_length: " << c.gp.window_length << "\n"
    << "  inducing_spacing: " << c.gp.inducing_spacing << "\n"
    << "  min_ground_points: " << c.gp.min_ground_points << "\n"
    << "  residual_sigma_floor: " << c.gp.residual_sigma_floor << "\n"
    << "step:\n"
    << "  radius: ";
  if (c.step.wheel_radius)
    o << kWheelRadius << "\n";
  else
    o << c.step.radius << "\n";
  o << "  isolated: " << isolatedStepName(c.step.isolated) << "\n";
  return o.str();
}

void applyRobotToFeatureConfig(FeatureConfig& config, double wheel_radius) {
  if (!config.step.wheel_radius) return;
  config.step.radius = wheel_radius;
  config.step.wheel_radius = false;
}

Status saveFeatureConfig(const std::string& path, const FeatureConfig& config) {
  return writeFileAtomic(path, formatFeatureConfig(config));
}

std::string featureConfigHash(const FeatureConfig& config) {
  std::string text = formatFeatureConfig(config);
  // gp.beam_noise came after boundaries were trained without it, which is beam_noise false: that value hashes
  // as the key's absence, so those boundaries and samples still load under a config that sets it false (and
  // are refused under the default true, whose features differ).
  if (!config.gp.beam_noise) {
    const std::string line = "  beam_noise: false\n";
    if (const size_t at = text.find(line); at != std::string::npos) text.erase(at, line.size());
  }
  return contentHash(text);
}

}  // namespace tread
