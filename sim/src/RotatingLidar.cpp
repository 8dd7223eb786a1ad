#include "tread/sim/RotatingLidar.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "SimRandom.hpp"
#include "tread/core/Labels.hpp"

namespace tread {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
using point_field::kFloat32;
using point_field::kUint16;
constexpr uint32_t kPointStep = 18;  // x, y, z, intensity FLOAT32 + ring UINT16, packed

// The 3D lidar's stream must differ from the 2D lidar's (seeded with `seed` itself) and from the intrinsic
// bias table's (serial * golden ratio + 0x5EED).
uint64_t streamSeed(uint64_t seed) {
  return seed * 0xD1B54A32D192ED03ull + 0x3D11DA2ull;
}

}  // namespace

void CloudTruth::reset(int beams) {
  const auto n = static_cast<size_t>(beams);
  cls.assign(n, static_cast<uint8_t>(TruthClass::NoReturn));
  obstacle_type.assign(n, 0);
  material.assign(n, 0);
  hit.assign(n, Eigen::Vector3f::Constant(kNaN));
  true_range.assign(n, kNaN);
  point.assign(n, -1);
}

RotatingLidar::RotatingLidar(const SceneLidar3d& lidar, uint64_t seed)
    : lidar_(lidar), rng_(std::make_unique<SimRandom>(streamSeed(seed))) {
  if (lidar_.elevations.empty() || lidar_.columns < 1 || !(lidar_.rate_hz > 0.0))
    throw std::invalid_argument("RotatingLidar: needs rings, columns and a positive rate");
  period_ns_ = static_cast<int64_t>(std::llround(1e9 / lidar_.rate_hz));
  directions_.resize(static_cast<size_t>(beamCount()));
  for (int c = 0; c < columns(); ++c)
    for (int r = 0; r < rings(); ++r) {
      const double az = azimuth(c), el = lidar_.elevations[static_cast<size_t>(r)];
      directions_[static_cast<size_t>(c * rings() + r)] =
          Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
}

RotatingLidar::~RotatingLidar() = default;
RotatingLidar::RotatingLidar(RotatingLidar&&) noexcept = default;
RotatingLidar& RotatingLidar::operator=(RotatingLidar&&) noexcept = default;

double RotatingLidar::azimuth(int column) const {
  return -std::numbers::pi + (column + 0.5) * 2.0 * std::numbers::pi / columns();
}

Eigen::Vector3d RotatingLidar::direction(int column, int ring) const {
  return directions_[static_cast<size_t>(column * rings() + ring)];
}

void RotatingLidar::castTurn(const SceneGeometry& geometry, const Scene& scene,
                             const Eigen::Isometry3d& sensor_pose, int64_t stamp_ns, SimulatedCloud& out) {
  const int n = beamCount();
  CloudTruth& truth = out.truth;
  truth.reset(n);
  out.sensor_pose = sensor_pose;
  PointCloud2Message& m = out.cloud;
  m.stamp_ns = stamp_ns;
  m.frame_id = lidar_.frame_id;
  m.height = 1;
  m.fields = {{"x", 0, kFloat32, 1},
              {"y", 4, kFloat32, 1},
              {"z", 8, kFloat32, 1},
              {"intensity", 12, kFloat32, 1},
              {"ring", 16, kUint16, 1}};
  m.is_bigendian = false;
  m.point_step = kPointStep;
  m.is_dense = true;  // no-returns are dropped, not published as NaN points
  m.data.clear();
  m.data.reserve(static_cast<size_t>(n) * kPointStep);
  const Eigen::Vector3d origin = sensor_pose.translation();
  const Eigen::Matrix3d rot = sensor_pose.linear();
  // Rays a little beyond range_max still hit, so that noise can carry a true range just inside the limit out.
  const double cast_limit = lidar_.range_max + 0.5;
  int32_t points = 0;
  for (int b = 0; b < n; ++b) {
    const auto sb = static_cast<size_t>(b);
    const Eigen::Vector3d d = rot * directions_[sb];
    const RayHit h = geometry.cast(origin, d, cast_limit);
    if (!h.hit) continue;
    const HitTruth ht = geometry.classify(h, scene.robot);
    truth.obstacle_type[sb] = static_cast<uint8_t>(ht.obstacle_type);
    truth.material[sb] = static_cast<uint8_t>(h.material);
    truth.hit[sb] = h.point.cast<float>();
    truth.true_range[sb] = static_cast<float>(h.t);
    const SceneMaterial& mat = scene.materials[static_cast<size_t>(h.material)];
    const double cos_a = std::max(std::abs(h.normal.dot(d)), 1e-3);
    double range = h.t + lidar_.noise_sigma * rng_->normal();
    // Surface micro-relief moves the echo along the normal: along the beam that is 1 / cos(incidence) longer.
    if (mat.roughness > 0.0) range += mat.roughness * rng_->normal() / std::max(cos_a, 0.2);
    const bool lost = rng_->uniform() < mat.dropout + mat.specular * (1.0 - cos_a);
    if (lost || range < lidar_.range_min || range > lidar_.range_max) continue;  // stays NoReturn
    truth.cls[sb] = static_cast<uint8_t>(ht.obstacle ? TruthClass::Obstacle : TruthClass::Traversable);
    truth.point[sb] = points++;
    const Eigen::Vector3f p = (range * directions_[sb]).cast<float>();
    const auto intensity = static_cast<float>(mat.intensity);
    const auto ring = static_cast<uint16_t>(b % rings());
    uint8_t bytes[kPointStep];
    std::memcpy(bytes, p.data(), 12);  // little-endian host, as the message declares
    std::memcpy(bytes + 12, &intensity, 4);
    std::memcpy(bytes + 16, &ring, 2);
    m.data.insert(m.data.end(), bytes, bytes + kPointStep);
  }
  m.width = static_cast<uint32_t>(points);
  m.row_step = m.point_step * m.width;
}

}  // namespace tread
