#include "tread/features/GpHyperparameterFit.hpp"

#include <algorithm>
#include <cmath>

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include "tread/features/SquaredExponentialGp.hpp"

namespace tread {

namespace {

class NegativeLogLikelihood final : public ceres::FirstOrderFunction {
 public:
  NegativeLogLikelihood(const std::vector<GpTrainingSet>& sets, const std::vector<double>& means)
      : sets_(sets), means_(means) {}
  int NumParameters() const override { return 3; }
  bool Evaluate(const double* p, double* cost, double* gradient) const override {
    const GpHyperparameters h{std::exp(p[0]), std::exp(p[1]), std::exp(p[2])};
    SquaredExponentialGp gp(h);
    double total = 0.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < sets_.size(); ++k) {
      if (!gp.fit(sets_[k].xy, sets_[k].z, means_[k], sets_[k].extra_variance)) return false;
      total += gp.logMarginalLikelihood();
      if (gradient) g += gp.logMarginalLikelihoodGradient();
    }
    *cost = -total;
    if (gradient)
      for (int i = 0; i < 3; ++i) gradient[i] = -g(i);
    return std::isfinite(*cost);
  }

 private:
  const std::vector<GpTrainingSet>& sets_;
  const std::vector<double>& means_;
};

}  // namespace

GpFitResult GpHyperparameterFit::fit(const std::vector<GpTrainingSet>& sets_in,
                                     const GpHyperparameters& start) {
  GpFitResult res;
  res.hyper = start;
  std::vector<GpTrainingSet> sets;
  std::vector<double> means;
  for (const auto& s : sets_in) {
    if (s.xy.size() < 3 || s.xy.size() != s.z.size()) continue;
    if (!s.extra_variance.empty() && s.extra_variance.size() != s.xy.size()) continue;
    sets.push_back(s);
    std::vector<double> z = s.z;
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
    means.push_back(z[z.size() / 2]);
  }
  if (sets.empty()) return res;
  double p[3] = {std::log(start.signal_sigma), std::log(start.length_scale), std::log(start.noise_sigma)};
  ceres::GradientProblem problem(new NegativeLogLikelihood(sets, means));
  ceres::GradientProblemSolver::Options options;
  options.max_num_iterations = 100;
  options.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, p, &summary);
  res.hyper = {std::exp(p[0]), std::exp(p[1]), std::exp(p[2])};
  res.log_likelihood = -summary.final_cost;
  res.iterations = static_cast<int>(summary.iterations.size());
  res.converged = summary.IsSolutionUsable();
  return res;
}

}  // namespace tread
