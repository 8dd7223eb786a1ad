// tread calibrate: flat-floor calibration of one sensor's mount and per-beam range bias (doc/calibration.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>

#include "Command.hpp"
#include "OptionChecks.hpp"
#include "PipelineInputs.hpp"
#include "Progress.hpp"
#include "tread/calib/CalibrationPlot.hpp"
#include "tread/calib/FloorCalibrator.hpp"
#include "tread/calib/StaticSegmentFinder.hpp"
#include "tread/core/JoinedText.hpp"
#include "tread/core/PoseTrack.hpp"
#include "tread/io/AtomicFile.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/CalibrationFile.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/runtime/BagReplay.hpp"

namespace tread::app {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// A calibration is per bin of the description's table: when a tenth of the beams fall into a bin that a
/// nearer beam took, the bins are coarser than the driver's beams and the description is another sensor's or
/// another driver setting's (the pipeline warns from 1 %); a calibration of it would be written for a table
/// the bag does not have. Beams beyond the bins' span are no reason: the described bins are calibrated as
/// they are. The share counts every bin of every scan as a beam, so it is at most the true share.
Status refuseOtherTable(const BeamFaultCounts& faults, size_t scans, const SensorModel& sensor) {
  constexpr double kRefuseSharedShare = 0.1;
  const auto shared = static_cast<double>(faults.unbinned_shared);
  const double beams = shared + static_cast<double>(scans) * static_cast<double>(sensor.beamCount());
  if (!(shared > kRefuseSharedShare * beams)) return Status::ok();
  std::ostringstream m;
  m.setf(std::ios::fixed);
  m.precision(1);
  m << faults.unbinned_shared << " of the scans' beams (at least " << 100.0 * shared / beams
    << " %) fall into a bin of " << sensor.id() << "'s table (" << sensor.beamCount()
    << " bins) that a nearer beam took: the bins are coarser than the driver's beams, so the sensor "
       "description is not this bag's sensor; give the one whose table the driver publishes (tread sensor "
       "init writes it from the bag; for a driver whose table varies from scan to scan, write a table at "
       "least as fine as its densest scans: angle_min, angle_increment, beam_count)";
  return Status::badInput(m.str());
}

// FNV-1a 64: identifies the inputs a calibration came from (not a security hash).
class InputHash {
 public:
  void add(const std::string& bytes) {
    for (unsigned char c : bytes) {
      h_ ^= c;
      h_ *= 0x100000001b3ULL;
    }
  }
  std::string hex() const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  uint64_t h_ = 0xcbf29ce484222325ULL;
};

class CalibrateCommand : public Command {
 public:
  std::string name() const override { return "calibrate"; }
  std::string description() const override {
    return "Flat-floor calibration: fit the sensor's pitch and roll and each beam's range bias from a static "
           "bag";
  }
  void setup(CLI::App& sub) override {
    // No --calib (this command makes one) and no features: calibration needs the binned ranges only.
    InputOptions which;
    which.features_config = false;
    which.calibration = false;
    in_.addOptions(sub, which)->required();
    sub.add_option("--out", out_, "CALIB.yaml to write")->required();
    sub.add_option("--plot", plot_, "Write a PNG of per-beam floor height before and after");
    sub.add_option("--min-static", min_static_, "Shortest static stretch to use [s]")
        ->check(finiteIn(0.0, 3600.0))
        ->capture_default_str();
    sub.add_flag("--json", json_, "Print the result as JSON on stdout");
  }

  int run(CLI::App&) override {
    // Every input and both outputs, before anything is opened or written (io/OutputPath.hpp).
    PathCheck paths;
    in_.addTo(paths);
    paths.output("--out", out_).output("--plot", plot_).extension("--plot", plot_, ".png", "a PNG image");
    if (Status s = paths.check(); !s) return reportStatus(s);
    auto inputs = loadInputs(in_, "calibrate", false);
    if (!inputs) return reportStatus(inputs.status());
    if (Status s = checkRobotFiles(paths, in_, *inputs); !s) return reportStatus(s);
    inputs->config.compute_features = false;
    const SensorModel& sensor = inputs->sensor;
    auto replay = openBagReplay(in_.bag, in_.topics());
    if (!replay) return reportStatus(replay.status());
    auto pipeline = makePipeline(*inputs);
    std::vector<BinnedScan> scans;
    PoseTrack odom = PoseTrack::unbounded();  // the static-segment finder looks at the whole bag
    std::vector<ImuSample> imu;
    BeamFaultCounts faults;
    (*replay)->onImu([&](const ImuSample& s) { imu.push_back(s); });
    (*replay)->onOdometry([&](const OdometrySample& s) { odom.add(s.pose); });
    {
      Progress progress("reading " + in_.bag, (*replay)->scanCount());
      (*replay)->onProgress([&](int64_t done, int64_t) { progress.update(done); });
      Status st = (*replay)->run(*pipeline, [&](const ScanResult& r, const SensorLogEvent&) {
        BinnedScan b = r.binned;
        // Ranges, validity and angle offsets are needed (the fit uses the measured angles); dropping the rest
        // keeps long bags in memory.
        b.intensity = {};
        b.time_offset = {};
        faults += b.faults;
        scans.push_back(std::move(b));
        return Status::ok();
      });
      if (!st) return reportStatus(st);
    }
    if (scans.empty())
      return reportStatus(Status::badInput(in_.bag + ": no scans on topic " + in_.scan_topic));
    if (Status s = refuseOtherTable(faults, scans.size(), sensor); !s)
      return reportStatus(s.withContext(in_.bag));

    StaticSegmentOptions so;
    so.min_duration_s = min_static_;
    auto segments = StaticSegmentFinder(sensor, so).find(scans, odom, imu);
    if (!segments) return reportStatus(segments.status().withContext(in_.bag));
    auto report = FloorCalibrator(sensor).calibrate(scans, segments->segments);
    if (!report) return reportStatus(report.status().withContext(in_.bag));

    InputHash hash;
    auto bag = BagReader::open(in_.bag);
    if (!bag) return reportStatus(bag.status());
    for (const auto& f : (*bag)->files()) {
      auto bytes = readFile(f);
      if (!bytes) return reportStatus(bytes.status());
      hash.add(*bytes);
      // The messages an unclosed .db3 still holds in its write-ahead log were read too (doc/bags.md).
      if (std::error_code ec; std::filesystem::file_size(f + "-wal", ec) > 0 && !ec) {
        auto wal = readFile(f + "-wal");
        if (!wal) return reportStatus(wal.status());
        hash.add(*wal);
      }
    }
    for (const auto& f : {in_.sensor, in_.robot}) {
      if (f.empty()) continue;
      auto bytes = readFile(f);
      if (!bytes) return reportStatus(bytes.status());
      hash.add(*bytes);
    }
    SensorCalibration& calib = report->calibration;
    calib.input_hash = hash.hex();

    if (!plot_.empty()) {
      auto png = CalibrationPlot().render(sensor, report->height_before, report->height_after);
      if (!png) return reportStatus(png.status());
      if (Status s = writeFileAtomic(plot_, std::span<const uint8_t>(*png)); !s.isOk())
        return reportStatus(s);
    }
    if (Status s = saveCalibration(out_, calib); !s.isOk()) return reportStatus(s);

    const int floor_beams = calib.beam_count - static_cast<int>(calib.uncalibrated.size());
    double static_s = 0.0;
    for (const auto& seg : segments->segments) static_s += seg.durationS();
    if (json_) {
      JsonWriter j;
      j.beginObject()
          .field("out", out_)
          .field("motion_source", motionSourceName(segments->source))
          .field("motion_note", segments->source_note)
          .field("static_segments", segments->segments.size())
          .field("static_seconds", static_s)
          .field("scans_used", calib.scans_used);
      j.key("mount").beginObject();
      j.field("x", calib.mount.x).field("y", calib.mount.y).field("z", calib.mount.z);
      j.field("roll", calib.mount.roll).field("pitch", calib.mount.pitch).field("yaw", calib.mount.yaw);
      j.endObject();
      j.key("held").beginArray();
      for (const auto& h : calib.held) j.value(h);
      j.endArray();
      j.field("pitch_sigma", calib.pitch_sigma)
          .field("roll_sigma", calib.roll_sigma)
          .field("pitch_sigma_with_height", report->pitch_sigma_with_height)
          .field("height_over_sin_tilt", report->fit.height_over_sin_tilt)
          .field("height_over_sin_tilt_sigma", calib.height_over_sin_tilt_sigma)
          .field("dtilt_dh", calib.dtilt_dh)
          .field("gauge_projection_norm", calib.gauge_projection_norm)
          .field("noise_sigma", calib.noise_sigma)
          .field("preset_noise_sigma", report->preset_noise_sigma)
          .field("height_noise_sigma", calib.height_noise_sigma)
          .field("residual_rms_before", calib.residual_rms_before)
          .field("residual_rms_after", calib.residual_rms_after)
          .field("floor_beams", floor_beams)
          .field("uncalibrated", calib.uncalibrated.size())
          .field("rejected", report->rejected.size())
          .field("rejected_by_spread", report->rejected_by_spread)
          .field("faulty_beams", faults.total())
          .field("input_hash", calib.input_hash);
      writePipelineFaults(j, pipeline->stats());
      j.key("warnings").beginArray();
      for (const auto& w : report->warnings) j.value(w);
      j.endArray().endObject();
      std::cout << j.str() << "\n";
    } else {
      std::printf("calibrated %s from %lld scans (%.1f s still, judged by %s)\n", calib.sensor_id.c_str(),
                  static_cast<long long>(calib.scans_used), static_s, motionSourceName(segments->source));
      std::printf("  pitch %.4f deg +- %.4f (%.4f with the height sigma), roll %.4f deg +- %.4f\n",
                  calib.mount.pitch * kRadToDeg, calib.pitch_sigma * kRadToDeg,
                  report->pitch_sigma_with_height * kRadToDeg, calib.mount.roll * kRadToDeg,
                  calib.roll_sigma * kRadToDeg);
      const std::string held = joinedText(calib.held);
      std::printf("  held: %s (height %.4f m from %s)\n", held.c_str(), calib.mount.z,
                  inputs->mount_file.c_str());
      std::printf("  h/sin(tilt) = %.4f m +- %.5f; d tilt/d h = %.3f deg per cm of height error\n",
                  report->fit.height_over_sin_tilt, calib.height_over_sin_tilt_sigma,
                  calib.dtilt_dh * 0.01 * kRadToDeg);
      std::printf("  range noise %.2f mm (datasheet %.2f mm), floor height noise %.2f mm\n",
                  calib.noise_sigma * 1e3, report->preset_noise_sigma * 1e3, calib.height_noise_sigma * 1e3);
      std::printf(
          "  floor height RMS %.2f mm before, %.2f mm after; %d floor beams, %zu uncalibrated, %zu "
          "rejected\n",
          calib.residual_rms_before * 1e3, calib.residual_rms_after * 1e3, floor_beams,
          calib.uncalibrated.size(), report->rejected.size());
      std::printf("%s", pipelineFaultsText(pipeline->stats()).c_str());
      for (const auto& w : report->warnings) std::printf("  warning: %s\n", w.c_str());
      std::printf("  wrote %s\n", out_.c_str());
    }
    return kExitOk;
  }

 private:
  PipelineInputs in_;
  std::string out_, plot_;
  double min_static_ = 5.0;
  bool json_ = false;
};

const bool calibrate_registered = registerCommand([] { return std::make_unique<CalibrateCommand>(); });

}  // namespace
}  // namespace tread::app
