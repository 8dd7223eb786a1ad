#pragma once
/// @file MergedBagReader.hpp
/// BagReader over the storage files of one bag, merged in log-time order (private to the io module).

#include <memory>
#include <string>
#include <vector>

#include "BagFileReader.hpp"
#include "tread/io/Bag.hpp"

namespace tread {

/// Merges the per-file message streams (each already in log-time order) by log time; equal times keep
/// file order. Topics are the union over files, in first-seen order, with counts summed, plus topics that
/// metadata.yaml declares but no file holds (an MCAP writer records no channel for a topic without messages),
/// with count 0.
class MergedBagReader : public BagReader {
 public:
  /// @param declared the topics metadata.yaml lists, with its counts: a topic without messages in the files
  ///   is still listed (count 0), and a count that differs from the files' is a note.
  /// @param notes what the open noticed before (BagReader::notes).
  MergedBagReader(BagStorage storage, std::vector<std::string> files,
                  std::vector<std::unique_ptr<BagFileReader>> readers, int metadata_version, bool reindexed,
                  const std::vector<BagTopic>& declared = {}, std::vector<std::string> notes = {},
                  BagCustomData custom_data = {});

  BagStorage storage() const override { return storage_; }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  const std::vector<std::string>& files() const override { return files_; }
  int metadataVersion() const override { return metadata_version_; }
  bool reindexed() const override { return reindexed_; }
  const std::vector<std::string>& notes() const override { return notes_; }
  const BagCustomData& customData() const override { return custom_data_; }
  Expected<bool> next(BagMessage& msg) override;
  Status rewind() override;
  BagCompressionCounts compression() const override;

 private:
  /// The next unread message of one file.
  struct Head {
    bool valid = false;
    BagMessage msg;
  };
  Status refill(size_t i);

  BagStorage storage_;
  std::vector<std::string> files_;
  std::vector<std::unique_ptr<BagFileReader>> readers_;
  int metadata_version_;
  bool reindexed_;
  std::vector<BagTopic> topics_;
  std::vector<std::string> notes_;
  BagCustomData custom_data_;
  std::vector<Head> heads_;
  bool primed_ = false;
};

}  // namespace tread
