#include "tread/runtime/ScanPipelineConfigFile.hpp"

#include "tread/yaml/YamlMapReader.hpp"

namespace tread {

namespace {

const ValueRange kSeconds = closedRange(0.0, 3600.0);  // no latency or age beyond an hour is plausible

Status readImu(YamlMapReader r, ImuPolicy& p) {
  const std::string mode = r.getChoice("mode", imuModeName(p.mode), {"off", "raw", "highpass"});
  p.mode = mode == "off" ? ImuMode::Off : mode == "raw" ? ImuMode::Raw : ImuMode::Highpass;
  p.time_constant = r.getDouble("time_constant", p.time_constant, positiveRange(3600.0));
  p.max_age = r.getDouble("max_age", p.max_age, kSeconds);
  p.gyro_propagation = r.getBool("gyro_propagation", p.gyro_propagation);
  return r.finish();
}

Status readStamps(YamlMapReader r, StampPolicy& p) {
  p.latency = r.getDouble("latency", p.latency, kSeconds);
  p.zero_uses_log_time = r.getBool("zero_uses_log_time", p.zero_uses_log_time);
  const std::string rep =
      r.getChoice("repeated", p.repeated == RepeatedStamp::Error ? "error" : "skip", {"error", "skip"});
  p.repeated = rep == "error" ? RepeatedStamp::Error : RepeatedStamp::Skip;
  p.jump_back_restart = r.getDouble("jump_back_restart", p.jump_back_restart, kSeconds);
  return r.finish();
}

Status readDeskew(YamlMapReader r, DeskewPolicy& p) {
  p.enabled = r.getBool("enabled", p.enabled);
  p.max_extrapolation = r.getDouble("max_extrapolation", p.max_extrapolation, closedRange(0.0, 10.0));
  return r.finish();
}

Status readKeepOut(YamlMapReader r, KeepOutPolicy& p) {
  p.residual_sigmas = r.getDouble("residual_sigmas", p.residual_sigmas, closedRange(0.0, 100.0));
  return r.finish();
}

}  // namespace

const char* imuModeName(ImuMode mode) {
  switch (mode) {
    case ImuMode::Off:
      return "off";
    case ImuMode::Raw:
      return "raw";
    case ImuMode::Highpass:
      break;
  }
  return "highpass";
}

Expected<ScanPipelineConfig> loadScanPipelineConfig(const std::string& path, ScanPipelineConfig c) {
  auto root = loadYamlFile(path);
  if (!root) return root.status();
  YamlMapReader r(*root, path);
  // An absent section reads as an empty map (defaults); a section that is not a map fails in its reader.
  for (Status sub :
       {readImu(r.childReader("imu"), c.imu), readStamps(r.childReader("stamps"), c.stamps),
        readDeskew(r.childReader("deskew"), c.deskew), readKeepOut(r.childReader("keep_out"), c.keep_out)})
    if (!sub) return sub;
  c.angle_offset_warning = r.getDouble("angle_offset_warning", c.angle_offset_warning, closedRange(0.0, 0.5));
  if (Status s = r.finish(); !s) return s;
  return c;
}

}  // namespace tread
