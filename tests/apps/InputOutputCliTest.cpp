// Issue 13, parts 1-4 from the command line: no output may name an input (or another output, or a device),
// no input may be something that blocks or is not a file, and every such mistake is exit 2 with one line
// naming the file. Every fixture is made here, in a temporary folder. The path checks run before any input is
// opened, and the loaders refuse before the bag is opened, so no case needs a real bag: each costs one start
// of the program. The checks themselves are tested in io/OutputPathTest and core/InputFileTest.
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "SmallBag.hpp"
#include "TestData.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/DescriptionYaml.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;
using test::runTread;
using test::shellQuote;

const char* const kSquare = "[[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]";

/// A CALIB.yaml of zero bias for the shipped URG-04LX description.
void writeCalibration(const fs::path& sensor, const fs::path& out) {
  auto s = loadSensorDescription(sensor.string());
  ASSERT_TRUE(s) << s.status().message();
  SensorCalibration c;
  c.sensor_id = s->id();
  c.beam_count = s->beamCount();
  c.angle_min = s->angleMin();
  c.angle_increment = s->angleIncrement();
  c.mount = s->mount();
  c.range_bias.assign(static_cast<size_t>(c.beam_count), 0.0);
  ASSERT_TRUE(saveCalibration(out.string(), c).isOk());
}

/// Descriptions and a bag folder that is only a name (the checks refuse before it would be opened).
struct Paper {
  test::TempDir tmp;
  fs::path bag = tmp / "bag";
  fs::path sensor = tmp / "sensor.yaml";
  fs::path robot = tmp / "robot.yaml";
  Paper() {
    fs::create_directory(bag);
    test::writeBytes(bag / "metadata.yaml", "not read\n");
    test::writeBytes(bag / "bag_0.db3", "not read");
    test::writeBytes(sensor, test::readBytes(test::sourceDir() / "data/sensors/urg04lx.yaml"));
    test::writeBytes(robot, "name: r\nfootprint: " + std::string(kSquare) +
                                "\nsensors:\n  - name: front\n    sensor: sensor.yaml\n");
  }
  std::string inputs() const {
    return "--bag " + shellQuote(bag) + " --robot " + shellQuote(robot) + " --sensor " + shellQuote(sensor);
  }
};

void expectRefused(const test::RunResult& r, const std::string& what, const std::vector<std::string>& names) {
  EXPECT_EQ(r.exit_code, 2) << what << ": " << r.err;
  EXPECT_TRUE(test::oneLine(r.err)) << what << ": " << r.err;
  for (const auto& n : names) EXPECT_NE(r.err.find(n), std::string::npos) << what << ": " << r.err;
}

TEST(InputOutputCli, AnOutputNamingAnInputIsRefusedAndTheInputKept) {
  // The cases, one per command and output option (the inputs of every per-scan command go through
  // the same PipelineInputs::addTo; io/OutputPathTest covers the comparison itself). The files only need to
  // exist: the check refuses before any is read.
  Paper f;
  const fs::path calib = f.tmp / "CALIB.yaml", pred = f.tmp / "pred.tbt";
  const fs::path labels = f.bag / "truth" / "labels.tbt";
  fs::create_directory(f.bag / "truth");
  for (const fs::path& p : {calib, pred, labels}) test::writeBytes(p, "keep " + p.filename().string());
  std::map<fs::path, std::string> before;
  for (const fs::path& p :
       {f.bag / "bag_0.db3", f.bag / "metadata.yaml", f.robot, f.sensor, calib, pred, labels})
    before[p] = test::readBytes(p);
  fs::create_symlink(f.bag / "bag_0.db3", f.tmp / "link.db3");
  const std::string classify = "classify --method baseline " + f.inputs() + " --calib " + shellQuote(calib);
  const std::string features = "features " + f.inputs() + " --calib " + shellQuote(calib);
  const std::string calibrate = "calibrate " + f.inputs();
  const std::string eval = "eval --pred " + shellQuote(pred) + " --truth " + shellQuote(f.bag);
  const std::string new_file = shellQuote(f.tmp / "new.out");
  const std::vector<std::pair<std::string, fs::path>> cases = {
      {classify + " --out ", f.bag / "metadata.yaml"},
      {classify + " --out ", f.tmp / "link.db3"},  // a link to an input is the input
      {classify + " --out ", f.robot},
      {features + " --out ", calib},
      {features + " --out " + new_file + " --csv ", f.bag / "bag_0.db3"},
      {calibrate + " --out ", f.sensor},
      {calibrate + " --out " + new_file + " --plot ", f.bag / "bag_0.db3"},
      {eval + " --json-out ", labels},
      {eval + " --roc ", pred},
  };
  for (const auto& [args, out] : cases)
    expectRefused(runTread(args + shellQuote(out)), args + out.string(), {out.string(), "input"});
  for (const auto& [path, bytes] : before) EXPECT_EQ(test::readBytes(path), bytes) << path;
  EXPECT_FALSE(fs::exists(f.tmp / "new.out"));
}

TEST(InputOutputCli, TheSameFileAsTwoOutputsIsRefused) {
  Paper f;
  const std::string out = shellQuote(f.tmp / "f.tbt");
  const auto r = runTread("features " + f.inputs() + " --out " + out + " --csv " + out);
  expectRefused(r, "--out f --csv f", {"--csv", "--out", (f.tmp / "f.tbt").string()});
  EXPECT_FALSE(fs::exists(f.tmp / "f.tbt"));
}

TEST(InputOutputCli, AnOutputThatIsNotARegularFileIsNeverReplaced) {
  Paper f;
  const fs::path fifo = f.tmp / "fifo.tbt";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::vector<fs::path> specials = {fifo};
  // A character device made here (1:3, the null device) needs privileges; /dev/full is the system's own.
  const fs::path node = f.tmp / "node";
  if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) specials.push_back(node);
  if (fs::exists("/dev/full")) specials.push_back("/dev/full");
  for (const fs::path& out : specials) {
    const auto type = fs::status(out).type();
    const auto r = runTread("classify --method baseline " + f.inputs() + " --out " + shellQuote(out));
    expectRefused(r, out.string(), {out.string(), "not a regular file"});
    EXPECT_EQ(fs::status(out).type(), type) << out;
  }
  // The atomic writer refuses too (for a writer reached without the command's check).
  EXPECT_EQ(saveCalibration(fifo.string(), SensorCalibration{}).code(), StatusCode::BadInput);
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
}

TEST(InputOutputCli, AnOutputInsideABagFolderIsRefused) {
  Paper f;
  const fs::path scene = f.tmp / "scene.yaml";
  test::writeBytes(scene, "not read\n");
  const std::vector<std::string> cases = {
      "bag convert " + shellQuote(f.bag) + " " + shellQuote(f.bag / "out"),
      "bag convert " + shellQuote(f.bag) + " " + shellQuote(f.bag),
      "simulate --scene " + shellQuote(scene) + " --out " + shellQuote(f.bag / "sub"),
      "classify --method baseline " + f.inputs() + " --out " + shellQuote(f.bag / "pred.tbt"),
  };
  for (const auto& args : cases) expectRefused(runTread(args), args, {f.bag.string()});
  EXPECT_EQ(test::strayEntries(f.bag, {"bag_0.db3", "metadata.yaml"}), std::vector<std::string>{});
}

TEST(InputOutputCli, AFifoInputIsRefusedWithoutBlocking) {
  Paper f;
  const fs::path fifo = f.tmp / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string out = " --out " + shellQuote(f.tmp / "o.tbt");
  const std::string bag = " --bag " + shellQuote(f.bag);
  // The robot names the FIFO as its sensor file: refused by the loader, which opens nothing that blocks.
  test::writeBytes(f.tmp / "r2.yaml", "name: r\nfootprint: " + std::string(kSquare) +
                                          "\nsensors:\n  - name: front\n    sensor: fifo.yaml\n");
  for (const std::string& args :
       {"features" + bag + " --sensor " + shellQuote(fifo) + out,
        "features" + bag + " --sensor " + shellQuote(f.sensor) + " --calib " + shellQuote(fifo) + out,
        "features" + bag + " --robot " + shellQuote(f.tmp / "r2.yaml") + out,
        "eval --pred " + shellQuote(fifo) + " --truth " + shellQuote(f.bag)})
    expectRefused(test::runTreadWithin(20, args), args, {"fifo.yaml", "FIFO"});
}

TEST(InputOutputCli, AFolderWhereAFileIsExpectedIsBadInputNamingIt) {
  Paper f;
  const fs::path dir = f.tmp / "adir";
  fs::create_directory(dir);
  const std::string out = " --out " + shellQuote(f.tmp / "o.tbt");
  const std::string bag = " --bag " + shellQuote(f.bag);
  for (const std::string& args :
       {"features" + bag + " --sensor " + shellQuote(dir) + out,
        "features" + bag + " --sensor " + shellQuote(f.sensor) + " --calib " + shellQuote(dir) + out,
        "simulate --scene " + shellQuote(dir) + " --out " + shellQuote(f.tmp / "b2")})
    expectRefused(runTread(args), args, {dir.string(), "folder"});
  // Files a loader finds, not named on the command line: a robot's sensor file, a bag's metadata.yaml.
  test::writeBytes(f.tmp / "r2.yaml", "name: r\nfootprint: " + std::string(kSquare) +
                                          "\nsensors:\n  - name: front\n    sensor: adir\n");
  expectRefused(runTread("features" + bag + " --robot " + shellQuote(f.tmp / "r2.yaml") + out),
                "robot's sensor", {dir.string(), "folder"});
  fs::remove(f.bag / "metadata.yaml");
  fs::create_directory(f.bag / "metadata.yaml");
  expectRefused(runTread("bag info " + shellQuote(f.bag)), "metadata folder",
                {(f.bag / "metadata.yaml").string(), "folder"});
}

TEST(InputOutputCli, SymlinkLoopsAreBadInputNamingTheFile) {
  test::TempDir tmp;
  fs::create_directory(tmp / "loop");
  fs::create_symlink("b.db3", tmp / "loop" / "a.db3");
  fs::create_symlink("a.db3", tmp / "loop" / "b.db3");
  expectRefused(runTread("bag info " + shellQuote(tmp / "loop")), "a.db3 -> b.db3 -> a.db3",
                {"symbolic link loop", (tmp / "loop").string()});
  fs::create_directory(tmp / "meta");
  test::writeBytes(tmp / "meta" / "x.db3", "");
  fs::create_symlink("metadata.yaml", tmp / "meta" / "metadata.yaml");
  expectRefused(runTread("bag info " + shellQuote(tmp / "meta")), "metadata.yaml -> metadata.yaml",
                {"symbolic link loop", (tmp / "meta" / "metadata.yaml").string()});
  fs::create_symlink("self.yaml", tmp / "self.yaml");
  expectRefused(
      runTread("simulate --scene " + shellQuote(tmp / "self.yaml") + " --out " + shellQuote(tmp / "b")),
      "--scene loop", {"symbolic link loop", (tmp / "self.yaml").string()});
}

TEST(InputOutputCli, NonNumbersInAFootprintAreBadInputNamingTheFile) {
  Paper f;
  const fs::path robot = f.tmp / "bad_robot.yaml";
  const auto write = [&](const std::string& v) {
    test::writeBytes(robot,
                     "name: r\nfootprint: [[-0.2, -0.2], [0.2, " + v + "], [0.2, 0.2], [-0.2, 0.2]]\n");
  };
  // Every value through the loader (no yaml-cpp "bad conversion" escapes), two through the program.
  for (const char* v : {"abc", "\"\"", "null", "~", "true", "[]", "{}", ".nan"}) {
    write(v);
    auto r = loadRobotDescription(robot.string());
    ASSERT_FALSE(r) << v;
    EXPECT_EQ(r.status().code(), StatusCode::BadInput) << v;
    EXPECT_NE(r.status().message().find("'footprint'"), std::string::npos) << r.status().message();
  }
  for (const char* v : {"abc", "{}"}) {
    write(v);
    const auto r =
        runTread("classify --method baseline --bag " + shellQuote(f.bag) + " --robot " + shellQuote(robot) +
                 " --sensor " + shellQuote(f.sensor) + " --out " + shellQuote(f.tmp / "o.tbt"));
    expectRefused(r, v, {robot.string(), "footprint"});
  }
}

TEST(InputOutputCli, ValuesThatCannotBeRightAreBadInputNamingTheKey) {
  Paper f;
  const fs::path robot = f.tmp / "r.yaml", sensor = f.tmp / "s.yaml";
  const std::vector<std::tuple<std::string, std::string, std::string>> robots = {
      {"name: r\nwheel_radius: 0\nfootprint: " + std::string(kSquare) + "\n", "wheel_radius", ""},
      {"name: r\nfootprint: [[0, .nan], [1, 0], [1, 1]]\n", "footprint", "finite"},
      {"name: r\nfootprint: [[0, 0], [1, 0]]\n", "footprint", "three"},
      {"name: r\nfootprint: [[0, 0], [1, 1], [1, 0], [0, 1]]\n", "footprint", "crosses"},
  };
  for (const auto& [text, key, why] : robots) {
    test::writeBytes(robot, text);
    auto r = loadRobotDescription(robot.string());
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.status().message().find(key), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(why), std::string::npos) << r.status().message();
  }
  const std::vector<std::pair<std::string, std::string>> sensors = {
      {"preset: urg04lx\nrate_hz: 0\n", "rate_hz"},
      {"preset: vlp16_ring\nring: 99\n", "ring"},
      {"preset: vlp16_ring\nring: -1\n", "ring"},
      {"preset: urg04lx\nbeam_count: 1000000000\n", "beam_count"},
  };
  for (const auto& [text, key] : sensors) {
    test::writeBytes(sensor, text);
    auto s = loadSensorDescription(sensor.string());
    ASSERT_FALSE(s) << text;
    EXPECT_NE(s.status().message().find(key), std::string::npos) << s.status().message();
  }
  // Through the program: exit 2 at once, no allocation of a billion beams.
  test::writeBytes(robot, std::get<0>(robots[0]));
  expectRefused(runTread("classify --method baseline --bag " + shellQuote(f.bag) + " --robot " +
                         shellQuote(robot) + " --out " + shellQuote(f.tmp / "o.tbt")),
                "wheel_radius 0", {robot.string(), "wheel_radius"});
  for (const char* cmd : {"features", "classify --method baseline"})
    expectRefused(test::runTreadWithin(20, std::string(cmd) + " --bag " + shellQuote(f.bag) + " --robot " +
                                               shellQuote(f.robot) + " --sensor " + shellQuote(sensor) +
                                               " --out " + shellQuote(f.tmp / "o.tbt")),
                  "beam_count 1e9", {sensor.string(), "beam_count"});
  EXPECT_FALSE(fs::exists(f.tmp / "o.tbt"));
}

TEST(InputOutputCli, NumberOptionsThatCannotBeRightAreRefusedByName) {
  // CLI11's own Range lets NaN through; a NaN or negative duration must not reach the calibration.
  for (const char* value : {"nan", "-1", "1e9", "abc"}) {
    const auto r = test::runTread(std::string("calibrate --bag x --robot x --out x --min-static ") + value);
    EXPECT_EQ(r.exit_code, 2) << value << ": " << r.err;
    EXPECT_NE(r.err.find("--min-static"), std::string::npos) << r.err;
  }
  // A seed beyond 64 bits is not saturated into another seed, nor is "-1".
  for (const char* seed : {"99999999999999999999", "-1"}) {
    const auto r = test::runTread(std::string("simulate --scene x --out x --seed ") + seed);
    EXPECT_EQ(r.exit_code, 2) << seed << ": " << r.err;
    EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
  }
  const auto scans = test::runTread("features fit-gp --bag x --robot x --max-scans 0");
  EXPECT_EQ(scans.exit_code, 2) << scans.err;
  EXPECT_NE(scans.err.find("--max-scans"), std::string::npos) << scans.err;
}

TEST(InputOutputCli, AHugeSceneIsRefusedBeforeSimulating) {
  test::SmallBag paper(0.0);  // not simulated: only its scene text is used
  const std::string scene = test::readBytes(paper.scene);
  const fs::path big = paper.tmp / "big.yaml";
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"duration: 0.000000", "duration: 1e9"}, {"wait: 0.000000", "wait: 1e9"}}) {
    std::string text = scene;
    ASSERT_NE(text.find(from), std::string::npos) << text;
    text.replace(text.find(from), from.size(), to);
    test::writeBytes(big, text);
    expectRefused(test::runTreadWithin(
                      20, "simulate --scene " + shellQuote(big) + " --out " + shellQuote(paper.tmp / "b")),
                  to, {big.string(), "3600"});
  }
  EXPECT_FALSE(fs::exists(paper.tmp / "b"));
}

TEST(InputOutputCli, AnOutOfRangeCalibrationIsBadInputForEveryCommand) {
  Paper f;
  const fs::path calib = f.tmp / "CALIB.yaml";
  writeCalibration(f.sensor, calib);
  const std::string good = test::readBytes(calib);
  const size_t at = good.find("range_bias: [0");
  ASSERT_NE(at, std::string::npos) << good;
  // Both values through the loader, one through each command that reads a calibration.
  for (const auto& [v, cmd] : std::vector<std::pair<std::string, std::string>>{
           {"-1e9", "features "}, {"4294967296", "classify --method baseline "}}) {
    std::string bad = good;
    bad.replace(at + std::string("range_bias: [").size(), 1, v);
    test::writeBytes(calib, bad);
    auto loaded = loadCalibration(calib.string());
    ASSERT_FALSE(loaded) << v;
    EXPECT_EQ(loaded.status().code(), StatusCode::BadInput);
    const auto r = runTread(cmd + f.inputs() + " --calib " + shellQuote(calib) + " --out " +
                            shellQuote(f.tmp / "o.tbt"));
    expectRefused(r, cmd + v, {calib.string(), "range_bias"});
  }
}

TEST(InputOutputCli, AnUnwritableOutputIsBadInputNamingIt) {
  Paper f;
  const std::string classify = "classify --method baseline " + f.inputs() + " --out ";
  expectRefused(runTread(classify + shellQuote(f.tmp / "absent" / "o.tbt")), "missing folder",
                {(f.tmp / "absent").string(), "does not exist"});
  fs::create_directory(f.tmp / "outdir");
  expectRefused(runTread(classify + shellQuote(f.tmp / "outdir")), "a folder", {(f.tmp / "outdir").string()});
  expectRefused(runTread("bag convert " + shellQuote(f.bag) + " " + shellQuote(f.tmp / "absent" / "b")),
                "bag into a missing folder", {(f.tmp / "absent").string()});
  if (::geteuid() != 0) {  // root writes into a read-only folder anyway
    fs::create_directory(f.tmp / "ro");
    fs::permissions(f.tmp / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    expectRefused(runTread(classify + shellQuote(f.tmp / "ro" / "o.tbt")), "read-only folder",
                  {(f.tmp / "ro").string(), "not writable"});
    fs::permissions(f.tmp / "ro", fs::perms::owner_all);
  }
}

TEST(InputOutputCli, AMalformedSqliteSchemaIsOneLine) {
  test::TempDir tmp;
  const fs::path bag = tmp / "bag";
  {
    auto w = BagWriter::create(bag.string(), BagStorage::Sqlite3, "");
    ASSERT_TRUE(w) << w.status().message();
    BagTopic t;
    t.name = "/scan";
    t.type = "sensor_msgs/msg/LaserScan";
    ASSERT_TRUE((*w)->addTopic(t).isOk());
    ASSERT_TRUE((*w)->close().isOk());
  }
  const fs::path db3 = bag / "bag_0.db3";
  std::string bytes = test::readBytes(db3);
  const std::string table = "messages(id INTEGER PRIMARY";
  const size_t at = bytes.find(table);
  ASSERT_NE(at, std::string::npos);
  // "messages(id 'NTEGER\nPRIMARY ...": an unterminated quote holding a line break, which sqlite quotes in
  // its error message.
  bytes[at + 12] = '\'';
  bytes[at + 19] = '\n';
  test::writeBytes(db3, bytes);
  expectRefused(runTread("bag info " + shellQuote(bag)), "malformed schema", {db3.string(), "malformed"});
}

}  // namespace
}  // namespace tread
