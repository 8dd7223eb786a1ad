// collect -> train -> classify --method svdd on a short simulated drive, and the refusals of classify.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "TestData.hpp"
#include "tread/io/PredictionsFile.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

/// The indoor hall shortened to `seconds`.
fs::path hallScene(const test::TempDir& dir, double seconds) {
  return test::shortHallScene(dir.path(), seconds);
}

using test::q;

TEST(SvddClassifyCommand, CollectTrainClassifyLabelsEveryValidBeam) {
  test::TempDir dir;
  const std::string robot = q(test::sourceDir() / "data/robots/tetra_ds.yaml");
  for (const auto& [seed, bag] : {std::pair{"4", "train"}, {"5", "test"}}) {
    auto sim = test::runTread("simulate --scene " + q(hallScene(dir, 20.0)) + " --seed " + seed + " --out " +
                              q(dir / bag));
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  }
  auto collect = test::runTread("collect --bag " + q(dir / "train") + " --robot " + robot +
                                " --terrain pvc --out " + q(dir / "s.smp"));
  ASSERT_EQ(collect.exit_code, 0) << collect.err;
  auto train = test::runTread("train --samples " + q(dir / "s.smp") + " --robot " + robot +
                              " --terrain pvc --store " + q(dir / "store") + " --subsample 2000");
  ASSERT_EQ(train.exit_code, 0) << train.err;
  auto classify = test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + robot +
                                 " --store " + q(dir / "store") + " --terrain pvc --out " + q(dir / "p.tbt"));
  ASSERT_EQ(classify.exit_code, 0) << classify.err;
  auto pred = readPredictions((dir / "p.tbt").string());
  ASSERT_TRUE(pred) << pred.status().message();
  EXPECT_EQ(pred->meta.at("method"), "svdd");
  int64_t traversable = 0, obstacle = 0;
  for (const auto& scan : pred->scans)
    for (size_t b = 0; b < scan.label.size(); ++b) {
      traversable += scan.label[b] == labelCode(PredictedLabel::Traversable);
      obstacle += scan.label[b] == labelCode(PredictedLabel::Obstacle);
      if (scan.label[b] != labelCode(PredictedLabel::Unknown)) {
        EXPECT_EQ(scan.score[b] >= 0.0f, scan.label[b] == labelCode(PredictedLabel::Traversable));
      }
    }
  EXPECT_GT(traversable, 10000);
  EXPECT_GT(obstacle, 10000);
  // Against the simulator's truth (a development figure: 0.963 / 0.968 here, the walls make most obstacles).
  auto eval = test::runTread("eval --pred " + q(dir / "p.tbt") + " --truth " + q(dir / "test") + " --json");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  auto number = [&](const std::string& key) {
    const size_t at = eval.out.find("\"" + key + "\": ");
    return at == std::string::npos ? -1.0 : std::stod(eval.out.substr(at + key.size() + 4));
  };
  EXPECT_GT(number("recall"), 0.9) << eval.out.substr(0, 600);
  EXPECT_GT(number("specificity"), 0.9) << eval.out.substr(0, 600);
  // Each model alone: auto is moving where moving decides, else single_scan; sigma_h = 1 cm x |d_z|.
  std::map<std::string, Predictions> by_model;
  for (const std::string model : {"moving", "single_scan"}) {
    auto run = test::runTread("classify --method svdd --model " + model + " --bag " + q(dir / "test") +
                              " --robot " + robot + " --store " + q(dir / "store") + " --terrain pvc --out " +
                              q(dir / (model + ".tbt")));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    auto read = readPredictions((dir / (model + ".tbt")).string());
    ASSERT_TRUE(read) << read.status().message();
    EXPECT_EQ(read->meta.at("model"), model);
    by_model.emplace(model, std::move(*read));
  }
  ASSERT_TRUE(pred->has_sigma_h);
  const auto unknown = labelCode(PredictedLabel::Unknown);
  int64_t moving_only_unknown = 0;
  for (size_t k = 0; k < pred->scans.size(); ++k) {
    const auto& a = pred->scans[k];
    const auto& m = by_model.at("moving").scans[k];
    const auto& s1 = by_model.at("single_scan").scans[k];
    for (size_t b = 0; b < a.label.size(); ++b) {
      if (m.label[b] != unknown) {
        EXPECT_EQ(a.label[b], m.label[b]) << "scan " << k << " beam " << b;
      } else if (a.label[b] != unknown) {
        ++moving_only_unknown;
        EXPECT_EQ(a.label[b], s1.label[b]) << "scan " << k << " beam " << b;
      }
      if (a.label[b] != unknown) {
        EXPECT_NE(s1.label[b], unknown) << "single_scan decides every beam with features";
        EXPECT_GT(a.sigma_h[b], 0.0f);
        EXPECT_LE(a.sigma_h[b], 0.01f + 1e-6f) << "noise 1 cm times |d_z| <= 1";
      }
    }
  }
  EXPECT_GT(moving_only_unknown, 1000) << "the moving model leaves cold-window beams undecided";
  EXPECT_EQ(
      test::runTread("classify --method svdd --model any --bag " + q(dir / "test") + " --robot " + robot +
                     " --store " + q(dir / "store") + " --terrain pvc --out " + q(dir / "x.tbt"))
          .exit_code,
      2);
  EXPECT_EQ(test::runTread("classify --method baseline --model moving --bag " + q(dir / "test") +
                           " --robot " + robot + " --out " + q(dir / "x.tbt"))
                .exit_code,
            2);
  EXPECT_FALSE(fs::exists(dir / "x.tbt"));
  // A terrain without a boundary never borrows another's silently: the tightest stored boundary scores it,
  // every decided beam is at least risky, and the run says so once.
  auto granite =
      test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + robot + " --store " +
                     q(dir / "store") + " --terrain granite --out " + q(dir / "g.tbt"));
  ASSERT_EQ(granite.exit_code, 0) << granite.err;
  EXPECT_NE(granite.err.find("granite"), std::string::npos) << granite.err;
  EXPECT_NE(granite.err.find("tightest stored boundary ('pvc')"), std::string::npos) << granite.err;
  auto g = readPredictions((dir / "g.tbt").string());
  ASSERT_TRUE(g) << g.status().message();
  ASSERT_TRUE(g->has_level);
  int64_t decided = 0;
  for (const auto& scan : g->scans)
    for (size_t b = 0; b < scan.label.size(); ++b) {
      if (scan.label[b] == labelCode(PredictedLabel::Unknown)) continue;
      ++decided;
      EXPECT_NE(scan.level[b], labelCode(TraversabilityLevel::Safe))
          << "scan " << scan.stamp_ns << " beam " << b;
    }
  EXPECT_GT(decided, 10000);
  // A material map without default: its points outside every polygon are unknown terrain, scored with the
  // tightest boundary (here the store's only one, though every named material has its own) and said once.
  test::writeBytes(
      dir / "half.yaml",
      "materials:\n  - {name: pvc, polygon: [[-100, -100], [1, -100], [1, 100], [-100, 100]]}\n");
  auto half = test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + robot +
                             " --store " + q(dir / "store") + " --material-map " + q(dir / "half.yaml") +
                             " --out " + q(dir / "h.tbt") + " --json");
  ASSERT_EQ(half.exit_code, 0) << half.err;
  EXPECT_NE(half.err.find("(points outside every material region): they were scored with the tightest stored "
                          "boundary ('pvc')"),
            std::string::npos)
      << half.err;
  EXPECT_EQ(half.out.find("\"borrowed_boundary_beams\":0"), std::string::npos) << half.out;
  // A robot the store holds nothing for is refused.
  const fs::path other_robot = dir / "other.yaml";
  {
    std::ifstream in(test::sourceDir() / "data/robots/tetra_ds.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    text.replace(text.find("name: tetra-ds"), 14, "name: other-bot");
    text.replace(text.find("../sensors/"), 11, (test::sourceDir() / "data/sensors").string() + "/");
    std::ofstream(other_robot) << text;
  }
  auto none =
      test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + q(other_robot) +
                     " --store " + q(dir / "store") + " --terrain pvc --out " + q(dir / "n.tbt"));
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_NE(none.err.find("other-bot"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir / "n.tbt"));
  // The grid outputs: a bag of grids and labelled clouds, the nav2 map pair and the overview.
  auto mapped = test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + robot +
                               " --store " + q(dir / "store") + " --terrain pvc --out " + q(dir / "m.tbt") +
                               " --map-out " + q(dir / "map") + " --json");
  ASSERT_EQ(mapped.exit_code, 0) << mapped.err;
  for (const char* f : {"classified/metadata.yaml", "map.pgm", "map.yaml", "overview.png"})
    EXPECT_TRUE(fs::exists(dir / "map" / f)) << f;
  const auto stray = test::strayEntries(
      dir.path(), {"hall.yaml", "train", "test", "s.smp", "store", "p.tbt", "moving.tbt", "single_scan.tbt",
                   "g.tbt", "half.yaml", "h.tbt", "other.yaml", "m.tbt", "map"});
  EXPECT_TRUE(stray.empty()) << stray.front();
  auto again = test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + robot +
                              " --store " + q(dir / "store") + " --terrain pvc --out " + q(dir / "m2.tbt") +
                              " --map-out " + q(dir / "map"));
  EXPECT_EQ(again.exit_code, 2) << "an existing map folder is never replaced";
  EXPECT_FALSE(fs::exists(dir / "m2.tbt"));
  // Features computed with another configuration would not mean the same.
  const fs::path cfg = dir / "features.yaml";
  std::ofstream(cfg) << "window:\n  size: 7\n  min_entries: 5\n";
  auto other = test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + robot +
                              " --store " + q(dir / "store") + " --terrain pvc --features-config " + q(cfg) +
                              " --out " + q(dir / "o.tbt"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("feature configuration"), std::string::npos) << other.err;
  auto usage = test::runTread("classify --method svdd --bag " + q(dir / "test") + " --robot " + robot +
                              " --out " + q(dir / "u.tbt"));
  EXPECT_EQ(usage.exit_code, 2);
}

}  // namespace
}  // namespace tread
