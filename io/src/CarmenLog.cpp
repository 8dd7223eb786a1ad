#include "tread/io/CarmenLog.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string_view>

#include "tread/core/AsciiCase.hpp"
#include "tread/core/Limits.hpp"

namespace tread {

namespace {

// Max-range values CARMEN laser drivers write (SICK 8 m/32 m/80 m modes as logged).
constexpr double kSentinels[] = {50.0, 51.2, 81.9};
constexpr double kSentinelTolerance = 0.2;
constexpr float kRangeMin = 0.01f;
constexpr size_t kPoseFields = 6;
constexpr double kMaxTimeSeconds = 9.0e9;  // int64 nanoseconds reach 9.2e9 s

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

/// A timestamp in seconds whose nanoseconds an int64_t holds (CARMEN's are Unix seconds).
bool isTime(double t) {
  return std::isfinite(t) && std::abs(t) < kMaxTimeSeconds;
}

bool toDouble(std::string_view s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

Status parseFlaser(const std::vector<std::string_view>& tok, const std::string& where, CarmenScan& out) {
  double n_d = 0;
  if (tok.size() < 2 || !toDouble(tok[1], n_d) || n_d < 1 || n_d != std::floor(n_d))
    return Status::badInput(where + ": FLASER beam count is missing or not a positive integer");
  if (n_d > static_cast<double>(kMaxRangesPerScan))
    return Status::badInput(where + ": FLASER beam count " + std::string(tok[1]) + " is above the " +
                            std::to_string(kMaxRangesPerScan) + " a scan may hold");
  const auto n = static_cast<size_t>(n_d);
  // n ranges + 6 pose values + at least the ipc timestamp.
  if (tok.size() < 2 + n + kPoseFields + 1)
    return Status::badInput(where + ": FLASER declares " + std::to_string(n) +
                            " beams but the line has only " + std::to_string(tok.size()) +
                            " fields (needs at least " + std::to_string(2 + n + kPoseFields + 1) + ")");
  LaserScan& s = out.scan;
  s.ranges.resize(n);
  for (size_t i = 0; i < n; ++i) {
    double r;
    if (!toDouble(tok[2 + i], r))
      return Status::badInput(where + ": FLASER range " + std::to_string(i) + " is not a number");
    s.ranges[i] = static_cast<float>(r);
  }
  double v[kPoseFields];
  for (size_t k = 0; k < kPoseFields; ++k)
    if (!toDouble(tok[2 + n + k], v[k]))
      return Status::badInput(where + ": FLASER pose field " + std::to_string(k + 1) + " is not a number");
  out.pose = {v[0], v[1], v[2]};
  out.odom_pose = {v[3], v[4], v[5]};
  size_t k = 2 + n + kPoseFields;
  if (!toDouble(tok[k], out.ipc_timestamp) || !isTime(out.ipc_timestamp))
    return Status::badInput(where + ": FLASER ipc_timestamp is not a time in seconds");
  out.logger_timestamp = out.ipc_timestamp;
  ++k;
  // Optional: hostname, then logger timestamp; some logs have only the logger timestamp.
  if (k < tok.size()) {
    double t;
    if (toDouble(tok[k], t)) {
      out.logger_timestamp = t;
      ++k;
    } else {
      out.hostname = std::string(tok[k]);
      if (k + 1 < tok.size() && !toDouble(tok[k + 1], out.logger_timestamp))
        return Status::badInput(where + ": FLASER logger_timestamp is not a number");
      k += k + 1 < tok.size() ? 2 : 1;
    }
    if (!isTime(out.logger_timestamp))
      return Status::badInput(where + ": FLASER logger_timestamp is not a time in seconds");
  }
  // More fields than a hostname and a logger timestamp: the beam count does not match the ranges (one too
  // low would shift a range into the pose and the pose into the timestamps).
  if (k != tok.size())
    return Status::badInput(where + ": FLASER declares " + std::to_string(n) + " beams, but the line has " +
                            std::to_string(tok.size() - k) +
                            " more fields than ranges, pose, timestamps and hostname take: is the beam count "
                            "right?");
  // 180 deg field of view: 181/361 beams include both ends, 180/360 beams are 1 or 0.5 deg steps from -90
  // deg.
  const double fov = std::numbers::pi;
  s.angle_min = static_cast<float>(-fov / 2);
  s.angle_increment = static_cast<float>(n % 2 == 1 && n > 1 ? fov / static_cast<double>(n - 1)
                                                             : fov / static_cast<double>(n));
  s.angle_max = s.angle_min + s.angle_increment * static_cast<float>(n - 1);
  s.range_min = kRangeMin;
  s.stamp_ns = static_cast<int64_t>(std::llround(out.ipc_timestamp * 1e9));
  s.frame_id = "laser";
  return Status::ok();
}

}  // namespace

Expected<CarmenLog> loadCarmenLog(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Status::notFound(path + ": no such CARMEN log");
  gzFile gz = gzopen(path.c_str(), "rb");
  if (!gz) return Status::ioError(path + ": cannot open");
  CarmenLog log;
  std::string pending;
  std::vector<char> buf(1 << 16);
  int64_t line_no = 0;
  std::string first_binary;  ///< where the first line with a control byte is, "" for none
  Status status;
  auto handle = [&](std::string_view line) -> Status {
    ++line_no;
    // A CARMEN log is text. A control byte in a FLASER record means the record is damaged; elsewhere (a
    // comment, NUL padding, a DOS end-of-file mark) the line is skipped like any other record, but a file
    // with such lines and no FLASER record at all is no CARMEN log (random data, a binary file).
    const auto binary = std::find_if(line.begin(), line.end(), [](char ch) {
      const auto c = static_cast<unsigned char>(ch);
      return (c < 0x20 && c != '\t' && c != '\r' && c != '\f' && c != '\v') || c == 0x7f;
    });
    const auto tok = split(line);
    if (binary != line.end()) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(*binary));
      const std::string where = path + ":" + std::to_string(line_no) + ": holds the byte " + hex;
      if (!tok.empty() && tok[0] == "FLASER")
        return Status::badInput(where + " in its FLASER record, which is text (the record is corrupt)");
      if (first_binary.empty()) first_binary = where;
      log.other_records++;
      return Status::ok();
    }
    if (tok.empty()) return Status::ok();
    if (tok[0] != "FLASER") {
      log.other_records++;
      return Status::ok();
    }
    CarmenScan scan;
    scan.line = line_no;
    if (Status s = parseFlaser(tok, path + ":" + std::to_string(line_no), scan); !s) return s;
    log.scans.push_back(std::move(scan));
    return Status::ok();
  };
  while (status.isOk()) {
    const int got = gzread(gz, buf.data(), static_cast<unsigned>(buf.size()));
    if (got < 0) {
      int err = 0;
      const char* msg = gzerror(gz, &err);
      status =
          Status::badInput(path + ": corrupt gzip data after line " + std::to_string(line_no) + ": " + msg);
      break;
    }
    if (got == 0) break;
    pending.append(buf.data(), static_cast<size_t>(got));
    size_t start = 0, nl;
    while (status.isOk() && (nl = pending.find('\n', start)) != std::string::npos) {
      status = handle(std::string_view(pending).substr(start, nl - start));
      start = nl + 1;
    }
    pending.erase(0, start);
  }
  // A truncated gzip stream (cut anywhere, its trailer included) reads as a short file; zlib says so only
  // here, as Z_BUF_ERROR "unexpected end of file". A plain text log (read transparently) has no such end.
  int err = Z_OK;
  log.gzip = !gzdirect(gz);
  if (status.isOk()) {
    gzerror(gz, &err);
    if (err == Z_BUF_ERROR && log.gzip)
      status = Status::badInput(path + ": the gzip data ends early (the file is truncated after line " +
                                std::to_string(line_no) + ")");
    else if (err != Z_OK && err != Z_BUF_ERROR)
      status = Status::badInput(path + ": corrupt gzip data after line " + std::to_string(line_no));
  }
  gzclose(gz);
  if (status.isOk() && !pending.empty()) status = handle(pending);
  if (!status) return status;
  // zlib reads a file that is not gzip as plain text: under a gzip name that is a damaged or misnamed file.
  const std::string ext = asciiLowerCase(std::filesystem::path(path).extension().string());
  if (!log.gzip && ext == ".gz") return Status::badInput(path + ": named .gz but holds no gzip data");
  if (line_no == 0) return Status::badInput(path + ": is empty (no CARMEN records)");
  if (log.scans.empty() && !first_binary.empty())
    return Status::badInput(first_binary + ", and the file holds no FLASER record: not a CARMEN text log");

  float largest = 0.0f;
  for (const auto& s : log.scans)
    for (float r : s.scan.ranges)
      if (std::isfinite(r)) largest = std::max(largest, r);
  double range_max = largest;
  for (double sentinel : kSentinels)
    if (std::abs(largest - sentinel) <= kSentinelTolerance) {
      log.max_range_sentinel = sentinel;
      range_max = sentinel - kSentinelTolerance;
    }
  for (auto& s : log.scans) s.scan.range_max = static_cast<float>(range_max);
  return log;
}

}  // namespace tread
