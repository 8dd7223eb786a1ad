#include "tread/svdd/DecisionTable.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tread {

namespace {

/// Largest nodes per axis: a 2-D table of 2048^2 doubles is 32 MB, past any scan-rate cache benefit.
constexpr int kMaxNodes = 2048;
/// The guard is this many times the largest error measured in a cell: the samples (centre, edge midpoints)
/// are where a quadratic's bilinear error peaks, and the factor covers the higher-order terms between them.
constexpr double kGuardFactor = 2.0;
/// Floor of every guard, for cells where the samples happen to hit the model's values exactly.
constexpr double kGuardFloor = 1e-12;

/// Exact model scores at points given as fractional grid coordinates (gx, gy) in node steps.
Eigen::VectorXd exactAt(const SvddModel& model, const Eigen::MatrixXd& grid_points, const double* lower,
                        const double* step) {
  Eigen::MatrixXd z(grid_points.rows(), grid_points.cols());
  for (Eigen::Index k = 0; k < grid_points.cols(); ++k)
    z.col(k) = (grid_points.col(k).array() * step[k] + lower[k]).matrix();
  Eigen::VectorXd out;
  model.scoreRows(z, out);
  return out;
}

}  // namespace

DecisionTable DecisionTable::build(std::shared_ptr<const SvddModel> model, const FeatureBox& box,
                                   int resolution) {
  DecisionTable table;
  table.model_ = std::move(model);
  if (!table.model_) return table;
  const int dims = table.model_->dimension();
  if (dims > 2 || box.dimension() != dims || !(box.upper.array() > box.lower.array()).all()) return table;
  const int n = std::clamp(resolution, 2, kMaxNodes);
  table.dims_ = dims;
  table.nodes_ = n;
  for (int k = 0; k < dims; ++k) {
    table.lower_[k] = box.lower(k);
    table.upper_[k] = box.upper(k);
    table.step_[k] = (box.upper(k) - box.lower(k)) / (n - 1);
    table.inv_step_[k] = 1.0 / table.step_[k];
  }
  const int cells = n - 1;
  if (dims == 1) {
    Eigen::MatrixXd at_nodes(n, 1), at_mid(cells, 1);
    for (int i = 0; i < n; ++i) at_nodes(i, 0) = i;
    for (int i = 0; i < cells; ++i) at_mid(i, 0) = i + 0.5;
    const Eigen::VectorXd v = exactAt(*table.model_, at_nodes, table.lower_, table.step_);
    const Eigen::VectorXd mid = exactAt(*table.model_, at_mid, table.lower_, table.step_);
    table.values_.assign(v.data(), v.data() + n);
    table.guards_.resize(static_cast<size_t>(cells));
    for (int i = 0; i < cells; ++i) {
      const double err = std::abs(mid(i) - 0.5 * (v(i) + v(i + 1)));
      table.guards_[static_cast<size_t>(i)] = static_cast<float>(kGuardFactor * err + kGuardFloor);
    }
  } else {
    table.build2d();
  }
  table.max_guard_ = *std::max_element(table.guards_.begin(), table.guards_.end());
  return table;
}

void DecisionTable::build2d() {
  const int n = nodes_, cells = n - 1;
  // Nodes, centres, midpoints of the edges along x (i + 0.5, j) and along y (i, j + 0.5), as grid
  // coordinates.
  Eigen::MatrixXd nodes(n * n, 2), centres(cells * cells, 2), ex(cells * n, 2), ey(n * cells, 2);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) nodes.row(j * n + i) << i, j;
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) centres.row(j * cells + i) << i + 0.5, j + 0.5;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < cells; ++i) ex.row(j * cells + i) << i + 0.5, j;
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < n; ++i) ey.row(j * n + i) << i, j + 0.5;
  const Eigen::VectorXd v = exactAt(*model_, nodes, lower_, step_);
  const Eigen::VectorXd c = exactAt(*model_, centres, lower_, step_);
  const Eigen::VectorXd vx = exactAt(*model_, ex, lower_, step_);
  const Eigen::VectorXd vy = exactAt(*model_, ey, lower_, step_);
  values_.assign(v.data(), v.data() + v.size());
  auto node = [&](int i, int j) { return v(j * n + i); };
  auto xEdgeError = [&](int i, int j) {
    return std::abs(vx(j * cells + i) - 0.5 * (node(i, j) + node(i + 1, j)));
  };
  auto yEdgeError = [&](int i, int j) {
    return std::abs(vy(j * n + i) - 0.5 * (node(i, j) + node(i, j + 1)));
  };
  guards_.resize(static_cast<size_t>(cells) * cells);
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const double centre_interp = 0.25 * (node(i, j) + node(i + 1, j) + node(i, j + 1) + node(i + 1, j + 1));
      const double err = std::max({std::abs(c(j * cells + i) - centre_interp), xEdgeError(i, j),
                                   xEdgeError(i, j + 1), yEdgeError(i, j), yEdgeError(i + 1, j)});
      guards_[static_cast<size_t>(j) * cells + i] = static_cast<float>(kGuardFactor * err + kGuardFloor);
    }
}

double DecisionTable::score(const double* scaled) const {
  if (dims_ == 2) return score2d(scaled);
  if (dims_ == 1) return score1d(scaled[0]);
  if (!model_) return std::numeric_limits<double>::quiet_NaN();  // a default-constructed table
  return model_->score(scaled);
}

double DecisionTable::score1d(double y) const {
  if (!(y >= lower_[0] && y <= upper_[0])) return model_->score(&y);
  double u = (y - lower_[0]) * inv_step_[0];
  const int i = std::min(static_cast<int>(u), nodes_ - 2);
  u -= i;
  const double value = values_[static_cast<size_t>(i)] +
                       u * (values_[static_cast<size_t>(i) + 1] - values_[static_cast<size_t>(i)]);
  if (std::abs(value) <= guards_[static_cast<size_t>(i)]) return model_->score(&y);
  return value;
}

double DecisionTable::score2d(const double* y) const {
  if (!(y[0] >= lower_[0] && y[0] <= upper_[0] && y[1] >= lower_[1] && y[1] <= upper_[1]))
    return model_->score(y);
  double u = (y[0] - lower_[0]) * inv_step_[0], v = (y[1] - lower_[1]) * inv_step_[1];
  const int i = std::min(static_cast<int>(u), nodes_ - 2), j = std::min(static_cast<int>(v), nodes_ - 2);
  u -= i;
  v -= j;
  const double* p = &values_[static_cast<size_t>(j) * nodes_ + i];
  const double a = p[0] + u * (p[1] - p[0]);
  const double b = p[nodes_] + u * (p[nodes_ + 1] - p[nodes_]);
  const double value = a + v * (b - a);
  if (std::abs(value) <= guards_[static_cast<size_t>(j) * (nodes_ - 1) + i]) return model_->score(y);
  return value;
}

}  // namespace tread
