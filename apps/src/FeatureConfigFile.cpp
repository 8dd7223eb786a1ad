#include "FeatureConfigFile.hpp"

#include <sstream>

#include "tread/io/AtomicFile.hpp"
#include "tread/io/YamlFile.hpp"

namespace tread::app {

namespace {

void positive(YamlMapReader& r, const std::string& key, double v) {
  if (!(v > 0.0)) r.fail(key, "must be positive");
}

}  // namespace

Expected<FeatureConfig> loadFeatureConfig(const std::string& path) {
  auto node = loadYamlFile(path);
  if (!node) return node.status();
  FeatureConfig c;
  YamlMapReader root(*node, path);
  {
    auto r = root.childReader("window");
    c.window.size = r.getInt("size", c.window.size);
    c.window.min_entries = r.getInt("min_entries", c.window.min_entries);
    c.window.advance_distance = r.getNonNegative("advance_distance", c.window.advance_distance);
    c.window.sigma_floor = r.getDouble("sigma_floor", c.window.sigma_floor);
    c.window.recompute_every = r.getInt("recompute_every", c.window.recompute_every);
    if (c.window.size < 2) r.fail("size", "must be at least 2");
    if (c.window.min_entries < 2 || c.window.min_entries > c.window.size)
      r.fail("min_entries", "must lie in [2, size]");
    positive(r, "sigma_floor", c.window.sigma_floor);
    if (c.window.recompute_every < 1) r.fail("recompute_every", "must be at least 1");
    if (Status s = r.finish(); !s) return s;
  }
  {
    auto r = root.childReader("segmentation");
    c.segmentation.tolerance = r.getDouble("tolerance", c.segmentation.tolerance);
    c.segmentation.max_gap = r.getDouble("max_gap", c.segmentation.max_gap);
    c.segmentation.min_points = r.getInt("min_points", c.segmentation.min_points);
    positive(r, "tolerance", c.segmentation.tolerance);
    positive(r, "max_gap", c.segmentation.max_gap);
    if (Status s = r.finish(); !s) return s;
  }
  {
    auto r = root.childReader("ground");
    c.ground.max_slope = r.getNonNegative("max_slope", c.ground.max_slope);
    c.ground.expected_height = r.getDouble("expected_height", c.ground.expected_height);
    c.ground.height_tolerance = r.getNonNegative("height_tolerance", c.ground.height_tolerance);
    c.ground.min_length = r.getNonNegative("min_length", c.ground.min_length);
    c.ground.min_points = r.getInt("min_points", c.ground.min_points);
    if (Status s = r.finish(); !s) return s;
  }
  {
    auto r = root.childReader("gp");
    c.gp.hyper.signal_sigma = r.getDouble("signal_sigma", c.gp.hyper.signal_sigma);
    c.gp.hyper.length_scale = r.getDouble("length_scale", c.gp.hyper.length_scale);
    c.gp.hyper.noise_sigma = r.getDouble("noise_sigma", c.gp.hyper.noise_sigma);
    positive(r, "signal_sigma", c.gp.hyper.signal_sigma);
    positive(r, "length_scale", c.gp.hyper.length_scale);
    positive(r, "noise_sigma", c.gp.hyper.noise_sigma);
    const std::string prior = r.getString("prior", "auto");
    if (prior == "auto")
      c.gp.prior = SurfacePrior::Auto;
    else if (prior == "constant")
      c.gp.prior = SurfacePrior::Constant;
    else if (prior == "plane")
      c.gp.prior = SurfacePrior::Plane;
    else
      r.fail("prior", "must be auto, constant or plane");
    c.gp.one_sided = r.getBool("one_sided", c.gp.one_sided);
    c.gp.guard_radius = r.getDouble("guard_radius", c.gp.guard_radius);
    c.gp.guard_blocks = r.getInt("guard_blocks", c.gp.guard_blocks);
    c.gp.window_length = r.getDouble("window_length", c.gp.window_length);
    c.gp.inducing_spacing = r.getDouble("inducing_spacing", c.gp.inducing_spacing);
    c.gp.min_ground_points = r.getInt("min_ground_points", c.gp.min_ground_points);
    c.gp.residual_sigma_floor = r.getDouble("residual_sigma_floor", c.gp.residual_sigma_floor);
    positive(r, "guard_radius", c.gp.guard_radius);
    if (c.gp.guard_blocks < 1) r.fail("guard_blocks", "must be at least 1");
    if (!(c.gp.window_length > c.gp.guard_radius)) r.fail("window_length", "must exceed guard_radius");
    positive(r, "inducing_spacing", c.gp.inducing_spacing);
    positive(r, "residual_sigma_floor", c.gp.residual_sigma_floor);
    if (Status s = r.finish(); !s) return s;
  }
  {
    auto r = root.childReader("step");
    c.step.radius = r.getNonNegative("radius", c.step.radius);
    if (Status s = r.finish(); !s) return s;
  }
  if (Status s = root.finish(); !s) return s;
  return c;
}

Status saveFeatureConfig(const std::string& path, const FeatureConfig& c) {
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
    << "  guard_radius: " << c.gp.guard_radius << "\n"
    << "  guard_blocks: " << c.gp.guard_blocks << "\n"
    << "  window_length: " << c.gp.window_length << "\n"
    << "  inducing_spacing: " << c.gp.inducing_spacing << "\n"
    << "  min_ground_points: " << c.gp.min_ground_points << "\n"
    << "  residual_sigma_floor: " << c.gp.residual_sigma_floor << "\n"
    << "step:\n"
    << "  radius: " << c.step.radius << "\n";
  return writeFileAtomic(path, o.str());
}

}  // namespace tread::app
