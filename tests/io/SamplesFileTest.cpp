#include "tread/io/SamplesFile.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

SampleSet makeSet(const std::string& source, const std::vector<std::string>& materials, int n) {
  SampleSet s;
  SamplesHeader& h = s.header;
  h.robot = "tetra-ds";
  h.sensor_id = "urg04lx";
  h.beam_count = 682;
  h.angle_min = -2.0862138;
  h.angle_increment = 0.0061359233;
  h.feature_config_hash = "0123456789abcdef";
  h.calibration_hash = "";
  h.collection = "footprint";
  h.margin = 0.02;
  h.horizon = 3.0;
  h.sources = {source};
  h.materials = materials;
  h.meta = {{"robot_file", "a: b, [c] #d"}, {"empty", ""}};
  for (int k = 0; k < n; ++k) {
    Sample x;
    x.stamp_ns = 1'700'000'000'000'000'000LL + 100'000'000LL * (k / 10);
    x.bin = static_cast<uint16_t>(k % 682);
    x.material = static_cast<uint8_t>(k % materials.size());
    x.d_valid = k % 3 != 0;
    x.features = {x.d_valid ? 0.5f * k : 0.0f, -1.0f / 3.0f, 1e-30f, 0.01f * k, -0.25f};
    x.x = 0.001f * k;
    x.y = k % 7 == 0 ? std::numeric_limits<float>::quiet_NaN() : -0.5f;
    s.samples.push_back(x);
  }
  return s;
}

bool sameSample(const Sample& a, const Sample& b) {
  return a.stamp_ns == b.stamp_ns && a.source == b.source && a.bin == b.bin && a.material == b.material &&
         a.d_valid == b.d_valid && std::memcmp(a.features.data(), b.features.data(), 20) == 0 &&
         std::memcmp(&a.x, &b.x, 4) == 0 && std::memcmp(&a.y, &b.y, 4) == 0;
}

TEST(SamplesFile, RoundTripKeepsHeaderAndEveryRecordBitForBit) {
  test::TempDir dir;
  const SampleSet s = makeSet("drive1", {"granite", "pvc"}, 200'000);  // several read/write blocks
  const std::string path = (dir / "a.smp").string();
  ASSERT_TRUE(writeSamplesFile(path, s).isOk());
  auto r = readSamplesFile(path);
  ASSERT_TRUE(r) << r.status().message();
  const SamplesHeader& h = r->header;
  EXPECT_EQ(h.format_version, kSamplesFormatVersion);
  EXPECT_EQ(h.robot, "tetra-ds");
  EXPECT_EQ(h.sensor_id, "urg04lx");
  EXPECT_EQ(h.beam_count, 682);
  EXPECT_EQ(h.angle_min, s.header.angle_min);
  EXPECT_EQ(h.angle_increment, s.header.angle_increment);
  EXPECT_EQ(h.feature_config_hash, "0123456789abcdef");
  EXPECT_EQ(h.calibration_hash, "");
  EXPECT_EQ(h.collection, "footprint");
  EXPECT_EQ(h.margin, 0.02);
  EXPECT_EQ(h.horizon, 3.0);
  EXPECT_EQ(h.sources, s.header.sources);
  EXPECT_EQ(h.materials, s.header.materials);
  EXPECT_EQ(h.meta, s.header.meta);
  ASSERT_EQ(r->samples.size(), s.samples.size());
  for (size_t i = 0; i < s.samples.size(); ++i) ASSERT_TRUE(sameSample(r->samples[i], s.samples[i])) << i;
}

TEST(SamplesFile, EmptySetRoundTrips) {
  test::TempDir dir;
  const SampleSet s = makeSet("drive1", {"pvc"}, 0);
  ASSERT_TRUE(writeSamplesFile((dir / "e.smp").string(), s).isOk());
  auto r = readSamplesFile((dir / "e.smp").string());
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_TRUE(r->samples.empty());
}

TEST(SamplesFile, ReadsMillionsOfSamplesQuickly) {
  test::TempDir dir;
  const SampleSet s = makeSet("drive1", {"pvc"}, 2'000'000);
  const std::string path = (dir / "big.smp").string();
  ASSERT_TRUE(writeSamplesFile(path, s).isOk());
  const auto t0 = std::chrono::steady_clock::now();
  auto r = readSamplesFile(path);
  const double s_read = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->samples.size(), 2'000'000u);
  std::cout << "read 2,000,000 samples in " << s_read << " s\n";
  // 16 M samples (700 MB) must read in seconds: 2 M in well under one, even under the sanitizers.
  EXPECT_LT(s_read, 5.0);
}

TEST(SamplesFile, MergeReindexesSourcesAndMaterials) {
  SampleSet a = makeSet("drive1", {"granite", "pvc"}, 10);
  SampleSet b = makeSet("drive2", {"pvc", "asphalt"}, 10);
  b.header.calibration_hash = "feedfeedfeedfeed";
  auto m = mergeSampleSets({a, b}, {"a.smp", "b.smp"});
  ASSERT_TRUE(m) << m.status().message();
  EXPECT_EQ(m->header.sources, (std::vector<std::string>{"drive1", "drive2"}));
  EXPECT_EQ(m->header.materials, (std::vector<std::string>{"granite", "pvc", "asphalt"}));
  EXPECT_EQ(m->header.calibration_hash, "mixed");
  EXPECT_EQ(m->header.meta.at("merged_from"), "a.smp, b.smp");
  ASSERT_EQ(m->samples.size(), 20u);
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(m->samples[i].source, 0u);
    EXPECT_EQ(m->header.materials[m->samples[i].material], a.header.materials[a.samples[i].material]);
    EXPECT_EQ(m->samples[10 + i].source, 1u);
    EXPECT_EQ(m->header.materials[m->samples[10 + i].material], b.header.materials[b.samples[i].material]);
  }
}

TEST(SamplesFile, MergeRefusesMixedSensorRobotOrFeaturesNamingBothFiles) {
  const SampleSet a = makeSet("drive1", {"pvc"}, 3);
  const auto expectRefused = [&](SampleSet b, const std::string& what) {
    auto m = mergeSampleSets({a, std::move(b)}, {"first.smp", "second.smp"});
    ASSERT_FALSE(m) << what;
    EXPECT_EQ(m.status().code(), StatusCode::BadInput);
    EXPECT_NE(m.status().message().find("first.smp"), std::string::npos) << m.status().message();
    EXPECT_NE(m.status().message().find("second.smp"), std::string::npos) << m.status().message();
    EXPECT_NE(m.status().message().find(what), std::string::npos) << m.status().message();
  };
  SampleSet b = makeSet("drive2", {"pvc"}, 3);
  b.header.sensor_id = "lms111";
  expectRefused(b, "sensor");
  b = makeSet("drive2", {"pvc"}, 3);
  b.header.angle_increment *= 1.001;
  expectRefused(b, "sensor");
  b = makeSet("drive2", {"pvc"}, 3);
  b.header.beam_count = 541;
  expectRefused(b, "sensor");
  b = makeSet("drive2", {"pvc"}, 3);
  b.header.robot = "isr-m1";
  expectRefused(b, "robot");
  b = makeSet("drive2", {"pvc"}, 3);
  b.header.feature_config_hash = "ffffffffffffffff";
  expectRefused(b, "feature");
}

/// Status of reading a file whose bytes are `bytes`.
Status readBytesAsSamples(const test::TempDir& dir, const std::string& bytes) {
  const auto p = dir / "x.smp";
  test::writeBytes(p, bytes);
  return readSamplesFile(p.string()).status();
}

TEST(SamplesFile, TruncatedBadMagicNewerVersionAndBadIndicesAreBadInputNamingTheFile) {
  test::TempDir dir;
  const std::string path = (dir / "good.smp").string();
  ASSERT_TRUE(writeSamplesFile(path, makeSet("drive1", {"pvc", "granite"}, 50)).isOk());
  const std::string good = test::readBytes(path);
  const auto expectBad = [&](const std::string& bytes, const std::string& what) {
    const Status s = readBytesAsSamples(dir, bytes);
    EXPECT_EQ(s.code(), StatusCode::BadInput) << what << ": " << s.message();
    EXPECT_NE(s.message().find("x.smp"), std::string::npos) << what << ": " << s.message();
    EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
  };
  expectBad(good.substr(0, good.size() - 1), "truncated");                   // part of a record
  expectBad(good.substr(0, good.size() - kSampleRecordBytes), "truncated");  // a whole record
  expectBad(good + std::string(kSampleRecordBytes, '\0'), "after");          // one record too many
  expectBad(good.substr(0, 20), "truncated header");
  expectBad(good.substr(0, 10), "truncated header (10 bytes)");  // the magic, then part of the length
  expectBad(good.substr(0, 5), "magic");                         // not even the whole magic
  std::string bad = good;
  bad[3] = 'X';
  expectBad(bad, "magic");
  expectBad("", "magic");
  uint32_t len = 0;
  std::memcpy(&len, good.data() + 8, 4);
  const std::string header = good.substr(12, len);
  const auto withHeader = [&](std::string h) {
    const auto n = static_cast<uint32_t>(h.size());
    return good.substr(0, 8) + std::string(reinterpret_cast<const char*>(&n), 4) + h + good.substr(12 + len);
  };
  std::string h = header;
  h.replace(h.find("format_version: 1"), 17, "format_version: 2");
  expectBad(withHeader(h), "newer");
  h = header;
  h.replace(h.find("feature_config_hash"), 19, "feature_config_hush");
  expectBad(withHeader(h), "feature_config_hash");
  // A record whose material index points past the two materials.
  bad = good;
  bad[12 + len + 14] = 2;
  expectBad(bad, "out of range");
  bad = good;
  bad[12 + len + 8] = 1;  // source 1 of one source
  expectBad(bad, "out of range");
}

// Found by fuzz/fuzz_beam_table (fuzz/regressions/beam_table/): a 472-byte file whose header length or
// sample count is corrupt made the reader allocate gigabytes before it looked at the file's size.
TEST(SamplesFile, HeaderLengthOrSampleCountBeyondTheFileIsBadInputBeforeAllocating) {
  test::TempDir dir;
  const std::string path = (dir / "good.smp").string();
  ASSERT_TRUE(writeSamplesFile(path, makeSet("drive1", {"pvc"}, 3)).isOk());
  const std::string good = test::readBytes(path);
  std::string bad = good;
  const uint32_t huge = 0xD8010000u;  // 3.6 GB of header in a file of a few hundred bytes
  std::memcpy(bad.data() + 8, &huge, 4);
  Status s = readBytesAsSamples(dir, bad);
  EXPECT_EQ(s.code(), StatusCode::BadInput) << s.message();
  EXPECT_NE(s.message().find("truncated header"), std::string::npos) << s.message();
  uint32_t len = 0;
  std::memcpy(&len, good.data() + 8, 4);
  std::string header = good.substr(12, len);
  header.replace(header.find("samples: 3"), 10, "samples: 1099511627776");  // 2^40, the largest accepted
  const auto n = static_cast<uint32_t>(header.size());
  bad =
      good.substr(0, 8) + std::string(reinterpret_cast<const char*>(&n), 4) + header + good.substr(12 + len);
  s = readBytesAsSamples(dir, bad);
  EXPECT_EQ(s.code(), StatusCode::BadInput) << s.message();
  EXPECT_NE(s.message().find("announces 1099511627776 samples, the file holds 3"), std::string::npos)
      << s.message();
  // A folder at the path is bad input by name (the input-file rule), not an I/O error.
  fs::create_directory(dir / "folder.smp");
  s = readSamplesFile((dir / "folder.smp").string()).status();
  EXPECT_EQ(s.code(), StatusCode::BadInput) << s.message();
  EXPECT_NE(s.message().find("folder.smp"), std::string::npos) << s.message();
}

TEST(SamplesFile, WriteIsAtomicAndRefusesBadIndices) {
  test::TempDir dir;
  const std::string path = (dir / "a.smp").string();
  ASSERT_TRUE(writeSamplesFile(path, makeSet("drive1", {"pvc"}, 5)).isOk());
  const std::string before = test::readBytes(path);
  SampleSet bad = makeSet("drive1", {"pvc"}, 5);
  bad.samples[3].material = 1;
  EXPECT_EQ(writeSamplesFile(path, bad).code(), StatusCode::BadInput);
  EXPECT_EQ(test::readBytes(path), before) << "a failed write leaves the old file";
  EXPECT_TRUE(test::strayEntries(dir.path(), {"a.smp"}).empty());
  // Into a missing folder: an error, nothing created.
  EXPECT_FALSE(writeSamplesFile((dir / "no/such/b.smp").string(), makeSet("d", {"pvc"}, 1)).isOk());
  EXPECT_TRUE(test::strayEntries(dir.path(), {"a.smp"}).empty());
  // A folder at the path: the rename fails, the temporary goes.
  fs::create_directory(dir / "c.smp");
  fs::create_directory(dir / "c.smp" / "inner");
  EXPECT_FALSE(writeSamplesFile((dir / "c.smp").string(), makeSet("d", {"pvc"}, 1)).isOk());
  EXPECT_TRUE(test::strayEntries(dir.path(), {"a.smp", "c.smp"}).empty());
}

TEST(SamplesFile, RecordsWithABinOffTheTableAnImpossibleDFlagOrANonFiniteFeatureAreRefused) {
  test::TempDir dir;
  const std::string path = (dir / "a.smp").string();
  ASSERT_TRUE(writeSamplesFile(path, makeSet("drive1", {"pvc"}, 5)).isOk());
  const std::string good = test::readBytes(path);
  uint32_t len = 0;
  std::memcpy(&len, good.data() + 8, 4);
  const size_t record = 12 + len + 2 * 44;  // the third sample; bin at +12, d_valid at +15, d at +16
  auto refusedWith = [&](size_t at, const std::string& bytes) {
    std::string bad = good;
    bad.replace(at, bytes.size(), bytes);
    test::writeBytes(path, bad);
    auto r = readSamplesFile(path);
    EXPECT_FALSE(r);
    return r ? std::string() : r.status().message();
  };
  const uint16_t bin = 682;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::string m = refusedWith(record + 12, std::string(reinterpret_cast<const char*>(&bin), 2));
  EXPECT_NE(m.find("bin 682"), std::string::npos) << m;
  EXPECT_NE(m.find(path), std::string::npos) << m;
  m = refusedWith(record + 15, std::string(1, '\x07'));
  EXPECT_NE(m.find("d_valid 7"), std::string::npos) << m;
  // The third sample has d 1: flagged as without d, it is a damaged record.
  m = refusedWith(record + 15, std::string(1, '\0'));
  EXPECT_NE(m.find("sample 2: d 1 with d_valid 0"), std::string::npos) << m;
  m = refusedWith(record + 16 + 4 * 2, std::string(reinterpret_cast<const char*>(&nan), 4));
  EXPECT_NE(m.find("'residual'"), std::string::npos) << m;
  // A header whose beam table has no angle step cannot name a sensor's bins.
  std::string zero = good;
  const size_t at = zero.find("angle_increment: ");
  ASSERT_NE(at, std::string::npos);
  const size_t end = zero.find('\n', at);
  std::string line = "angle_increment: 0";
  line.resize(end - at, ' ');
  zero.replace(at, end - at, line);
  test::writeBytes(path, zero);
  auto r = readSamplesFile(path);
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("angle_increment"), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace tread
