#pragma once
/// @file Limits.hpp
/// Upper bounds of every size that comes from a file (doc/formats.md, "Bounds"). Each reader checks its
/// bound before it allocates, and refuses a file beyond it with BadInput naming the file and the bound: a
/// corrupt or hostile count must end in exit 2, never in an allocation that runs the machine out of memory.

#include <cstdint>

namespace tread {

/// Beams of a sensor description, a calibration, a beam table or a samples file (a 360 deg scan at 0.004
/// deg).
inline constexpr int kMaxBeamCount = 100000;
/// Ranges of one LaserScan message or CARMEN line (the same bound as the beam table it is binned onto).
inline constexpr int64_t kMaxRangesPerScan = 100000;
/// Points of one point cloud frame (KITTI, SemanticKITTI, CASIA); a 128-ring lidar gives about 260 000.
inline constexpr int64_t kMaxPointsPerCloud = 10000000;
/// Bytes of one bag message (a 10 M point cloud of 16-byte points plus its header).
inline constexpr uint64_t kMaxMessageBytes = uint64_t{256} << 20;
/// Bytes of one string inside a message (frame ids, topic and field names).
inline constexpr uint64_t kMaxMessageStringBytes = uint64_t{1} << 20;
/// Bytes of a YAML file (descriptions, CALIB.yaml, configurations, scenes, metadata.yaml); a CALIB.yaml
/// of kMaxBeamCount beams is about 4 MB.
inline constexpr uint64_t kMaxYamlBytes = uint64_t{64} << 20;
/// Bytes of one storage file of a bag recorded with rosbag2's zstd FILE compression, once decompressed into
/// a temporary file (a compressed file's frames may declare any size; this bounds the disk a hostile one fills).
inline constexpr uint64_t kMaxDecompressedBagFileBytes = uint64_t{64} << 30;
/// Cells of a saved whole-drive map (nav2 PGM + overview PNG: about 5 bytes a cell while it is written);
/// 2^26 is a 410 m square at 0.05 m. A longer drive's map is refused with BadInput, not allocated.
inline constexpr int64_t kMaxSavedMapCells = int64_t{1} << 26;

}  // namespace tread
