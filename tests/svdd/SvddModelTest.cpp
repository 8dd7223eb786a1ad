#include "tread/svdd/SvddModel.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>

namespace tread {
namespace {

namespace fs = std::filesystem;

/// A 2-D cloud shaped like scaled (sqrt d, r): half-normal in x, normal in y.
Eigen::MatrixXd cloud(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd x(n, 2);
  for (int i = 0; i < n; ++i) x.row(i) << std::abs(normal(rng)), normal(rng);
  return x;
}

/// Uniform points over and well beyond the cloud.
Eigen::MatrixXd probes(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-1.5, 6.0), uy(-6.0, 6.0);
  Eigen::MatrixXd z(n, 2);
  for (int i = 0; i < n; ++i) z.row(i) << ux(rng), uy(rng);
  return z;
}

class SvddModelFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tread_svdd_model_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string read(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void write(const std::string& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
  }
  void expectRefused(const std::string& text, const std::string& fragment, int dims = 2) {
    const std::string p = path("bad.model");
    write(p, text);
    auto m = SvddModel::load(p, dims);
    ASSERT_FALSE(m) << "accepted: " << text.substr(0, 200);
    EXPECT_EQ(m.status().code(), StatusCode::BadInput);
    EXPECT_EQ(m.status().message().rfind(p + ": ", 0), 0u) << m.status().message();
    EXPECT_NE(m.status().message().find(fragment), std::string::npos) << m.status().message();
    EXPECT_EQ(m.status().message().find('\n'), std::string::npos);
  }
  fs::path dir_;
};

TEST(SvddModel, Eq8FormAgreesWithLibsvmInSignAndValue) {
  const Eigen::MatrixXd x = cloud(2000, 7);
  const SvddParams params{0.5, 0.01};
  auto model = SvddModel::train(x, params);
  ASSERT_TRUE(model) << model.status().message();
  EXPECT_EQ(model->dimension(), 2);
  EXPECT_GE(model->supportVectorCount(), static_cast<int>(params.nu * 2000));
  EXPECT_NEAR(model->sumCoefficients(), params.nu * 2000, 1e-9 * params.nu * 2000);
  const double rho = model->rho();
  ASSERT_GT(rho, 0.0);

  const Eigen::MatrixXd z = probes(50000, 11);
  int inside = 0, outside = 0, compared = 0;
  for (Eigen::Index i = 0; i < z.rows(); ++i) {
    const Eigen::Vector2d p = z.row(i).transpose();
    const double lib = model->libsvmDecision(p.data());
    const double f = model->decisionValue(p.data());
    const double s = model->score(p.data());
    EXPECT_NEAR(f, lib, 1e-12 * rho);
    EXPECT_NEAR(s, 2.0 * f / model->sumCoefficients(), 1e-12);
    if (std::abs(lib) > 1e-9 * rho) {
      ++compared;
      EXPECT_EQ(s > 0.0, lib > 0.0) << "at (" << p.x() << ", " << p.y() << ")";
    }
    (lib > 0 ? inside : outside)++;
  }
  EXPECT_GT(inside, 5000);
  EXPECT_GT(outside, 5000);
  EXPECT_GT(compared, 49000);
  // Every training sample but about nu of them lies inside.
  Eigen::VectorXd s;
  model->scoreRows(x, s);
  EXPECT_GE((s.array() >= 0).count(), static_cast<Eigen::Index>(2000 * (1.0 - 2 * params.nu)));
  // R^2 is F at a margin support vector: there R^2 - F is about 0.
  EXPECT_GT(model->radiusSquared(), 0.0);
}

TEST(SvddModel, TheCentreDepthIsAboutTheDeepestScoreInside) {
  const Eigen::MatrixXd z = probes(20000, 3);
  for (double gamma : {0.05, 0.5, 2.0}) {
    auto m = SvddModel::train(cloud(1500, 1), {gamma, 0.01});
    ASSERT_TRUE(m) << m.status().message();
    Eigen::VectorXd s;
    m->scoreRows(z, s);
    const double deepest = s.maxCoeff();
    EXPECT_GT(m->centreDepth(), 0.0) << gamma;
    EXPECT_GE(m->centreDepth(), deepest - 1e-9) << gamma << ": no probe lies deeper than the modes";
    EXPECT_LE(m->centreDepth(), 1.05 * deepest) << gamma << ": 20,000 random probes come within 5 %";
    // Outside the scores fall to -2 rho / sum(a): for a wide kernel far deeper than the inside rises.
    const double far = 2.0 * m->rho() / m->sumCoefficients();
    if (gamma == 0.05) {
      EXPECT_LT(m->centreDepth(), 0.2 * far);
    }
  }
}

TEST(SvddModel, ScoreRowsMatchesScore) {
  auto model = SvddModel::train(cloud(1000, 3), {1.0, 0.02});
  ASSERT_TRUE(model);
  const Eigen::MatrixXd z = probes(3000, 5);  // more than one block
  Eigen::VectorXd rows;
  model->scoreRows(z, rows);
  ASSERT_EQ(rows.size(), z.rows());
  for (Eigen::Index i = 0; i < z.rows(); ++i) {
    const Eigen::Vector2d p = z.row(i).transpose();
    EXPECT_NEAR(rows(i), model->score(p.data()), 1e-12);
  }
}

TEST(SvddModel, TrainRefusesBadInput) {
  const Eigen::MatrixXd x = cloud(50, 1);
  EXPECT_EQ(SvddModel::train(x.topRows(1), {}).status().code(), StatusCode::BadInput);
  EXPECT_EQ(SvddModel::train(Eigen::MatrixXd(10, 0), {}).status().code(), StatusCode::BadInput);
  Eigen::MatrixXd nan = x;
  nan(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(SvddModel::train(nan, {}).status().code(), StatusCode::BadInput);
  for (double g : {0.0, -1.0, std::numeric_limits<double>::infinity()})
    EXPECT_EQ(SvddModel::train(x, {g, 0.1}).status().code(), StatusCode::BadInput) << g;
  for (double nu : {0.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_EQ(SvddModel::train(x, {0.5, nu}).status().code(), StatusCode::BadInput) << nu;
  EXPECT_TRUE(SvddModel::train(x, {0.5, 1.0}));
}

TEST_F(SvddModelFile, SaveLoadRoundTripScoresIdentically) {
  auto model = SvddModel::train(cloud(1500, 9), {0.7, 0.01});
  ASSERT_TRUE(model);
  const std::string p = path("m.model");
  ASSERT_TRUE(model->save(p).isOk());
  auto loaded = SvddModel::load(p, 2);
  ASSERT_TRUE(loaded) << loaded.status().message();
  EXPECT_EQ(loaded->supportVectorCount(), model->supportVectorCount());
  EXPECT_EQ(loaded->rho(), model->rho());
  EXPECT_EQ(loaded->params().gamma, model->params().gamma);
  EXPECT_EQ(loaded->radiusSquared(), model->radiusSquared());
  const Eigen::MatrixXd z = probes(5000, 2);
  for (Eigen::Index i = 0; i < z.rows(); ++i) {
    const Eigen::Vector2d q = z.row(i).transpose();
    EXPECT_EQ(loaded->score(q.data()), model->score(q.data()));
    EXPECT_EQ(loaded->libsvmDecision(q.data()), model->libsvmDecision(q.data()));
  }
  // Saving the loaded model gives the same bytes.
  ASSERT_TRUE(loaded->save(path("again.model")).isOk());
  EXPECT_EQ(read(path("again.model")), read(p));
}

TEST_F(SvddModelFile, LoadRefusesEveryTruncation) {
  auto model = SvddModel::train(cloud(300, 4), {0.5, 0.02});  // a few SVs: each cut is a file write
  ASSERT_TRUE(model);
  const std::string good = path("good.model");
  ASSERT_TRUE(model->save(good).isOk());
  const std::string text = read(good);
  const size_t sv_at = text.find("SV\n");
  ASSERT_NE(sv_at, std::string::npos);
  int mid_line = 0;
  for (size_t cut = 0; cut < text.size(); ++cut) {
    const std::string p = path("cut.model");
    write(p, text.substr(0, cut));
    auto m = SvddModel::load(p, 2);
    ASSERT_FALSE(m) << "accepted a file cut at byte " << cut << " of " << text.size();
    EXPECT_EQ(m.status().code(), StatusCode::BadInput) << cut;
    EXPECT_EQ(m.status().message().rfind(p + ": ", 0), 0u) << m.status().message();
    if (cut > sv_at + 3 && text[cut - 1] != '\n') ++mid_line;
  }
  EXPECT_GT(mid_line, 50);  // the cuts did fall inside SV lines
  EXPECT_TRUE(SvddModel::load(good, 2));
}

TEST_F(SvddModelFile, LoadRefusesMalformedModels) {
  auto model = SvddModel::train(cloud(400, 8), {0.5, 0.02});
  ASSERT_TRUE(model);
  ASSERT_TRUE(model->save(path("good.model")).isOk());
  const std::string text = read(path("good.model"));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  expectRefused(replaced("one_class", "c_svc"), "svm_type is not one_class");
  expectRefused(replaced("kernel_type rbf", "kernel_type linear"), "kernel_type is not rbf");
  expectRefused(replaced("gamma ", "gamma -"), "gamma must be > 0");
  expectRefused(replaced("nr_class 2", "nr_class 3"), "nr_class");
  expectRefused(replaced("rho ", "rho nan"), "rho needs one finite number");
  expectRefused(replaced("\nrho ", "\nlabel 1 2\nrho "), "unexpected header key 'label'");
  expectRefused(replaced("total_sv ", "total_sv 1"), "support vector lines, total_sv says");
  expectRefused(replaced(" 2:", " 3:"), "feature index 3, expected 2");
  expectRefused(replaced(" 1:", " 1:nan"), "is not index:finite_value");
  expectRefused(replaced(" 1:", " 1:1e999"), "is not index:finite_value");
  expectRefused(replaced("SV\n", "SV\n-"), "coefficient is not a finite number > 0");
  expectRefused(text + text.substr(text.find("SV\n") + 3,
                                   text.find('\n', text.find("SV\n") + 3) - text.find("SV\n") - 2),
                "support vector lines, total_sv says");
  expectRefused(text, "has 2 values, expected 3", 3);  // dimension mismatch, both ways
  expectRefused(text, "has 2 values, expected 1", 1);
  expectRefused("", "empty file");
  std::string garbage(3000, '\0');
  std::mt19937 rng(5);
  for (char& c : garbage) c = static_cast<char>(rng());
  garbage.back() = '\n';
  expectRefused(garbage, "line 1");
  expectRefused("svm_type one_class\nkernel_type rbf\n", "no SV section");
  EXPECT_EQ(SvddModel::load(path("missing.model"), 2).status().code(), StatusCode::NotFound);
  EXPECT_EQ(SvddModel::load(dir_.string(), 2).status().code(), StatusCode::BadInput);
}

TEST_F(SvddModelFile, SaveReportsAnUnwritablePath) {
  auto model = SvddModel::train(cloud(100, 8), {0.5, 0.05});
  ASSERT_TRUE(model);
  const Status s = model->save(path("no/such/dir/m.model"));
  EXPECT_EQ(s.code(), StatusCode::IoError);
}

TEST_F(SvddModelFile, LoadsLibsvmsOwnHandWrittenFormat) {
  // libsvm's writer: %.17g coefficients, %.8g values, a space before each newline.
  write(path("lib.model"),
        "svm_type one_class\nkernel_type rbf\ngamma 0.5\nnr_class 2\ntotal_sv 2\nrho 0.6\nSV\n"
        "0.5 1:0.1 2:-0.2 \n0.5 1:1 2:0.3 \n");
  auto m = SvddModel::load(path("lib.model"), 2);
  ASSERT_TRUE(m) << m.status().message();
  EXPECT_TRUE(std::isnan(m->params().nu));
  const double z[2] = {0.5, 0.0};
  const double expected = 0.5 * std::exp(-0.5 * (0.16 + 0.04)) + 0.5 * std::exp(-0.5 * (0.25 + 0.09)) - 0.6;
  EXPECT_NEAR(m->decisionValue(z), expected, 1e-15);
  EXPECT_NEAR(m->libsvmDecision(z), expected, 1e-15);
  EXPECT_NEAR(m->score(z), 2.0 * expected / 1.0, 1e-14);
}

}  // namespace
}  // namespace tread
