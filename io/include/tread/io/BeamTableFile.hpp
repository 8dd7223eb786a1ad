#pragma once
/// @file BeamTableFile.hpp
/// The per-scan, per-bin table file used for ground truth, predictions and features (doc/formats.md).
///
/// Layout (little-endian): magic "TRDBEAM1"; uint32 header length; header as YAML text
/// {kind, beam_count, columns: [{name, type}], meta: {string: string}}; then fixed-size records, one per
/// scan: int64 stamp_ns, then for each column beam_count values of its type (u8 or f32). Scans are keyed by
/// stamp.

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "tread/core/Status.hpp"
#include "tread/io/AtomicFile.hpp"

namespace tread {

/// On-disk type of a column.
enum class BeamColumnType : uint8_t { U8, F32 };

struct BeamColumn {
  std::string name;
  BeamColumnType type = BeamColumnType::F32;
};

/// What a table holds.
struct BeamTableHeader {
  std::string kind;  ///< "truth", "predictions", "features", ...
  int beam_count = 0;
  std::vector<BeamColumn> columns;
  std::map<std::string, std::string> meta;  ///< free-form provenance (scene, seed, method, ...)

  /// Index of a column by name, or -1.
  int columnIndex(const std::string& name) const;
};

/// One scan's row: values of every column, stored as float in memory (u8 columns hold 0..255).
struct BeamTableRecord {
  int64_t stamp_ns = 0;
  std::vector<std::vector<float>> columns;  ///< [column][bin]
};

/// Writes a table atomically: records go to a temporary file renamed into place by close().
class BeamTableWriter {
 public:
  BeamTableWriter() = default;

  /// @return IoError if the folder does not exist or the file cannot be created.
  static Expected<BeamTableWriter> create(const std::string& path, const BeamTableHeader& header);
  /// @return BadInput if the record's shape differs from the header, or for a write the user can fix (a full
  /// disk, a file-size limit: the reason named); IoError for another failed write. After a failed write
  /// nothing is left at the path or beside it.
  Status append(const BeamTableRecord& record);
  /// Flushes and renames into place. Without close() nothing appears at the path.
  Status close();

 private:
  AtomicFileWriter file_;
  BeamTableHeader header_;
  std::vector<uint8_t> buf_;
  Status failed_ = Status::ok();  ///< a failed append's status, which close() returns
};

/// A whole table in memory.
struct BeamTable {
  BeamTableHeader header;
  std::vector<BeamTableRecord> records;
  /// Index of the record with this stamp, or -1.
  int find(int64_t stamp_ns) const;
  std::map<int64_t, int> by_stamp;
};

/// Reads a table. @return BadInput naming the file for a bad magic, header or truncated records.
Expected<BeamTable> readBeamTable(const std::string& path);
/// Reads a table's header only (kind, columns, meta), without its records.
Expected<BeamTableHeader> readBeamTableHeader(const std::string& path);
/// Writes a table in one go (atomically).
Status writeBeamTable(const std::string& path, const BeamTable& table);
/// Writes the table as CSV: stamp_ns, bin, one column per table column (rows of all-NaN f32 kept).
Status writeBeamTableCsv(const std::string& path, const BeamTable& table);

}  // namespace tread
