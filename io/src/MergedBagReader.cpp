#include "MergedBagReader.hpp"

#include <algorithm>

namespace tread {

MergedBagReader::MergedBagReader(BagStorage storage, std::vector<std::string> files,
                                 std::vector<std::unique_ptr<BagFileReader>> readers, int metadata_version,
                                 bool reindexed, const std::vector<BagTopic>& declared,
                                 std::vector<std::string> notes, BagCustomData custom_data)
    : storage_(storage),
      files_(std::move(files)),
      readers_(std::move(readers)),
      metadata_version_(metadata_version),
      reindexed_(reindexed),
      notes_(std::move(notes)),
      custom_data_(std::move(custom_data)),
      heads_(readers_.size()) {
  for (const auto& r : readers_) {
    for (const auto& t : r->topics()) {
      auto it =
          std::find_if(topics_.begin(), topics_.end(), [&](const BagTopic& x) { return x.name == t.name; });
      if (it == topics_.end()) {
        topics_.push_back(t);
      } else {
        it->message_count += t.message_count;
        if (it->message_definition.empty()) {
          it->message_definition = t.message_definition;
          it->definition_encoding = t.definition_encoding;
        }
      }
    }
  }
  for (const auto& t : declared) {
    auto it =
        std::find_if(topics_.begin(), topics_.end(), [&](const BagTopic& x) { return x.name == t.name; });
    const int64_t held = it == topics_.end() ? 0 : it->message_count;
    // A recorder that stopped early or an edited folder: the files are what is read.
    if (t.message_count != held)
      notes_.push_back("metadata.yaml declares " + std::to_string(t.message_count) + " messages on " +
                       t.name + ", the files hold " + std::to_string(held) +
                       " (read as the files have them)");
    if (it == topics_.end()) {
      topics_.push_back(t);
      topics_.back().message_count = 0;
    }
  }
}

Status MergedBagReader::refill(size_t i) {
  auto got = readers_[i]->next(heads_[i].msg);
  if (!got) return got.status();
  heads_[i].valid = *got;
  return Status::ok();
}

Expected<bool> MergedBagReader::next(BagMessage& msg) {
  if (!primed_) {
    for (size_t i = 0; i < readers_.size(); ++i)
      if (Status s = refill(i); !s) return s;
    primed_ = true;
  }
  size_t best = heads_.size();
  for (size_t i = 0; i < heads_.size(); ++i)
    if (heads_[i].valid &&
        (best == heads_.size() || heads_[i].msg.log_time_ns < heads_[best].msg.log_time_ns))
      best = i;
  if (best == heads_.size()) return false;
  msg = std::move(heads_[best].msg);
  if (Status s = refill(best); !s) return s;
  return true;
}

BagCompressionCounts MergedBagReader::compression() const {
  BagCompressionCounts c;
  for (const auto& r : readers_) {
    if (r->compressedWhole()) ++c.compressed_files;
    c.compressed_messages += r->decompressedMessages();
    for (const auto& [compression, n] : r->chunkCompressions()) c.mcap_chunks[compression] += n;
  }
  return c;
}

Status MergedBagReader::rewind() {
  for (auto& r : readers_)
    if (Status s = r->rewind(); !s) return s;
  for (auto& h : heads_) h.valid = false;
  primed_ = false;
  return Status::ok();
}

}  // namespace tread
