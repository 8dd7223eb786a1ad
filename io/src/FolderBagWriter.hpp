#pragma once
/// @file FolderBagWriter.hpp
/// BagWriter that builds a bag folder in a temporary sibling and renames it into place (private).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "BagFileWriter.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/StagedFolder.hpp"

namespace tread {

/// Writes `<tmp>/<name>_0.<db3|mcap>` and `<tmp>/metadata.yaml` (version 8) and on close() renames
/// `<tmp>` to the bag path; destroyed without close(), it removes `<tmp>`, so nothing half-written remains.
class FolderBagWriter : public BagWriter {
 public:
  /// @return BadInput if `path` exists, NotFound if its parent folder does not, IoError otherwise.
  static Expected<std::unique_ptr<FolderBagWriter>> create(const std::string& path, BagStorage storage,
                                                           const std::string& mcap_compression);
  ~FolderBagWriter() override;

  Status addTopic(const BagTopic& topic) override;
  Status write(const BagMessage& msg) override;
  Status close() override;
  void setCustomData(BagCustomData data) override { custom_data_ = std::move(data); }

 private:
  FolderBagWriter() = default;

  std::unique_ptr<StagedFolder> folder_;  ///< the bag folder being written (removed unless committed)
  std::string path_, tmp_, file_name_;
  BagStorage storage_ = BagStorage::Sqlite3;
  std::unique_ptr<BagFileWriter> file_;
  std::vector<BagTopic> topics_;
  std::map<std::string, uint16_t> id_of_topic_;
  BagCustomData custom_data_;
  int64_t start_ns_ = 0, end_ns_ = 0, count_ = 0;
  bool closed_ = false;
};

}  // namespace tread
