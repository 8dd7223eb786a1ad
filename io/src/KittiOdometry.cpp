#include "tread/io/KittiOdometry.hpp"

#include <charconv>
#include <cmath>
#include <string_view>

#include "tread/io/AtomicFile.hpp"

namespace tread {
namespace {

// The longest KITTI sequence (sequence 08, 4,071 frames) has a poses.txt of about 0.5 MB; 256 MB refuses a
// wrong file before it is read into memory.
constexpr uint64_t kMaxFileBytes = 256ull << 20;
constexpr int kMatrixNumbers = 12;  // 3x4, row-major
// The files print 7 significant digits (poses.txt) or 13 (calib.txt): a rotation from either is orthonormal
// to about 1e-6, so 1e-3 refuses only a matrix that is not a rotation at all.
constexpr double kOrthonormalTolerance = 1e-3;

using Matrix34d = Eigen::Matrix<double, 3, 4>;

std::string where(const std::string& path, size_t line) {
  return path + ": line " + std::to_string(line);
}

/// The file split into lines (without the line break; a carriage return before it dropped).
std::vector<std::string_view> splitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

/// Parses exactly 12 finite numbers into a row-major 3x4 matrix.
Status parseMatrix(const std::vector<std::string_view>& words, size_t first, const std::string& at,
                   Matrix34d& out) {
  const size_t count = words.size() - first;
  if (count != kMatrixNumbers)
    return Status::badInput(at + ": expected " + std::to_string(kMatrixNumbers) +
                            " numbers (a 3x4 matrix), got " + std::to_string(count));
  for (int k = 0; k < kMatrixNumbers; ++k) {
    const std::string_view w = words[first + static_cast<size_t>(k)];
    double v = 0.0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || !std::isfinite(v))
      return Status::badInput(at + ": number " + std::to_string(k + 1) + " '" + std::string(w) +
                              "' is not a finite number");
    out(k / 4, k % 4) = v;
  }
  return Status::ok();
}

Status toIsometry(const Matrix34d& m, const std::string& at, Eigen::Isometry3d& out) {
  const Eigen::Matrix3d r = m.leftCols<3>();
  const double error = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(error <= kOrthonormalTolerance) || r.determinant() < 0.0)
    return Status::badInput(at + ": the 3x3 part is not a rotation (R R^T differs from I by " +
                            std::to_string(error) + ", det " + std::to_string(r.determinant()) + ")");
  out = Eigen::Isometry3d::Identity();
  out.linear() = r;
  out.translation() = m.col(3);
  return Status::ok();
}

/// Index of a calib.txt key (P0..P3 -> 0..3, Tr -> 4), or -1.
int calibKeyIndex(std::string_view key) {
  if (key == "Tr") return 4;
  if (key.size() == 2 && key[0] == 'P' && key[1] >= '0' && key[1] <= '3') return key[1] - '0';
  return -1;
}

}  // namespace

Expected<std::vector<Eigen::Isometry3d>> readKittiPoses(const std::string& path) {
  auto text = readFile(path, kMaxFileBytes);
  if (!text) return text.status();
  std::vector<Eigen::Isometry3d> poses;
  const auto lines = splitLines(*text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string at = where(path, i + 1);
    // An empty line would shift every later frame's pose by one: refused, not skipped.
    const auto words = splitWords(lines[i]);
    if (words.empty()) return Status::badInput(at + ": empty line (one pose per frame, 12 numbers)");
    Matrix34d m;
    if (Status s = parseMatrix(words, 0, at, m); !s) return s;
    Eigen::Isometry3d pose;
    if (Status s = toIsometry(m, at, pose); !s) return s;
    poses.push_back(pose);
  }
  if (poses.empty()) return Status::badInput(path + ": no pose (KITTI poses.txt: 12 numbers per line)");
  return poses;
}

Expected<KittiCalibration> readKittiCalibration(const std::string& path) {
  auto text = readFile(path, kMaxFileBytes);
  if (!text) return text.status();
  KittiCalibration calib;
  bool has_tr = false;
  const auto lines = splitLines(*text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string at = where(path, i + 1);
    const auto words = splitWords(lines[i]);
    if (words.empty()) continue;  // blank lines carry nothing and shift nothing
    const std::string_view head = words[0];
    if (head.size() < 2 || head.back() != ':')
      return Status::badInput(at + ": expected 'KEY: 12 numbers', got '" + std::string(head) + "'");
    const std::string_view key = head.substr(0, head.size() - 1);
    const int index = calibKeyIndex(key);
    if (index < 0)
      return Status::badInput(at + ": unknown key '" + std::string(key) + "' (known: P0, P1, P2, P3, Tr)");
    const bool repeated = index == 4 ? has_tr : calib.has_projection[static_cast<size_t>(index)];
    if (repeated) return Status::badInput(at + ": key '" + std::string(key) + "' repeated");
    Matrix34d m;
    if (Status s = parseMatrix(words, 1, at, m); !s) return s;
    if (index == 4) {
      if (Status s = toIsometry(m, at, calib.velo_to_cam); !s) return s;
      has_tr = true;
    } else {
      calib.projection[static_cast<size_t>(index)] = m;
      calib.has_projection[static_cast<size_t>(index)] = true;
    }
  }
  if (!has_tr) return Status::badInput(path + ": no 'Tr:' line (velodyne to camera 0)");
  return calib;
}

}  // namespace tread
