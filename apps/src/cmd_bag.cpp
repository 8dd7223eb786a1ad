// `tread bag info` and `tread bag convert`: inspect ROS 2 bags (sqlite3, MCAP) and CARMEN logs, convert bags.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "Command.hpp"
#include "Progress.hpp"
#include "tread/core/AsciiCase.hpp"
#include "tread/io/Bag.hpp"
#include "tread/io/BagInfo.hpp"
#include "tread/io/CarmenLog.hpp"
#include "tread/io/JsonWriter.hpp"
#include "tread/io/OutputPath.hpp"

namespace tread::app {

namespace {

std::string jsonString(const std::string& s) {
  return JsonWriter::quote(s);
}

std::string storageName(BagStorage s) {
  return s == BagStorage::Mcap ? "mcap" : "sqlite3";
}

/// CARMEN's log names: `.log` and `.clf` (the "carmen log file" of its tools), plain or gzipped, any case.
bool isCarmen(const std::string& path) {
  const std::string lower = asciiLowerCase(path);
  auto ends = [&](const std::string& suf) {
    return lower.size() >= suf.size() && lower.compare(lower.size() - suf.size(), suf.size(), suf) == 0;
  };
  return ends(".log.gz") || ends(".log") || ends(".clf.gz") || ends(".clf");
}

std::string scanJson(const ScanStats& s) {
  std::ostringstream o;
  o << "{\"scans\": " << s.scans << ", \"empty_scans\": " << s.empty_scans
    << ", \"beams_min\": " << s.beams_min << ", \"beams_median\": " << s.beams_median
    << ", \"beams_max\": " << s.beams_max << ", \"ranges\": " << s.ranges << ", \"invalid\": " << s.invalid()
    << ", \"invalid_fraction\": " << s.invalidFraction() << ", \"nan\": " << s.nan << ", \"inf\": " << s.inf
    << ", \"negative\": " << s.negative << ", \"below_range_min\": " << s.below_min
    << ", \"above_range_max\": " << s.above_max
    << ", \"distinct_angle_increments\": " << s.distinct_increments
    << ", \"non_finite_angle_increments\": " << s.non_finite_increments << "}";
  return o.str();
}

std::string scanText(const ScanStats& s) {
  char buf[512];
  std::snprintf(
      buf, sizeof(buf),
      "    beams min/median/max %lld/%lld/%lld, %lld empty scans, %lld distinct angle_increment values\n"
      "    ranges %lld, invalid %lld (%.2f %%): nan %lld, inf %lld, negative %lld, below range_min %lld, "
      "above range_max %lld\n",
      static_cast<long long>(s.beams_min), static_cast<long long>(s.beams_median),
      static_cast<long long>(s.beams_max), static_cast<long long>(s.empty_scans),
      static_cast<long long>(s.distinct_increments), static_cast<long long>(s.ranges),
      static_cast<long long>(s.invalid()), 100.0 * s.invalidFraction(), static_cast<long long>(s.nan),
      static_cast<long long>(s.inf), static_cast<long long>(s.negative), static_cast<long long>(s.below_min),
      static_cast<long long>(s.above_max));
  std::string text = buf;
  if (s.non_finite_increments > 0)
    text +=
        "    " + std::to_string(s.non_finite_increments) + " scans with a NaN or infinite angle_increment\n";
  return text;
}

/// rosbag2's compression as read: "none", or the files compressed whole and the messages compressed one by
/// one.
/// A bag's own text on one line: control characters shown as escapes (a value with a newline would print a
/// line that reads like one of bag info's own).
std::string visibleText(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\') {
      out += "\\\\";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

std::string compressionText(const BagInfo& info) {
  const BagCompressionCounts& c = info.compression;
  // MCAP's chunk compression is the storage file's own, beside rosbag2's: said on a line of its own, so
  // "compression: none" (rosbag2's) does not read as uncompressed chunks.
  std::string chunks;
  for (const auto& [compression, n] : c.mcap_chunks)
    chunks += (chunks.empty() ? "" : ", ") + std::to_string(n) + " " +
              (compression.empty() ? std::string("uncompressed") : compression);
  if (!chunks.empty()) chunks = "mcap chunks: " + chunks + "\n";
  if (c.compressed_files == 0 && c.compressed_messages == 0) return "compression: none\n" + chunks;
  std::string text;
  if (c.compressed_files > 0)
    text += "compression: zstd, FILE mode: " + std::to_string(c.compressed_files) + " of " +
            std::to_string(info.files.size()) + " storage files compressed whole\n";
  if (c.compressed_messages > 0)
    text += "compression: zstd, MESSAGE mode: " + std::to_string(c.compressed_messages) + " of " +
            std::to_string(info.message_count) + " messages\n";
  return text + chunks;
}

int carmenInfo(const std::string& path, bool json) {
  auto log = loadCarmenLog(path);
  if (!log) return reportStatus(log.status());
  ScanStatsAccumulator acc;
  for (const auto& s : log->scans) acc.add(s.scan);
  const ScanStats st = acc.finish();
  const double start = log->scans.empty() ? 0.0 : log->scans.front().ipc_timestamp;
  const double end = log->scans.empty() ? 0.0 : log->scans.back().ipc_timestamp;
  if (json) {
    std::cout << "{\"path\": " << jsonString(path)
              << ", \"storage\": \"carmen\", \"gzip\": " << (log->gzip ? "true" : "false")
              << ", \"scans\": " << st.scans << ", \"other_records\": " << log->other_records
              << ", \"max_range_sentinel\": " << log->max_range_sentinel
              << ", \"duration_s\": " << (end - start) << ", \"flaser\": " << scanJson(st) << "}\n";
  } else {
    std::cout << "log: " << path << "\nstorage: carmen (" << (log->gzip ? "gzip text" : "plain text")
              << ")\nFLASER scans: " << st.scans << "\nother records skipped: " << log->other_records
              << "\nmax-range sentinel: " << log->max_range_sentinel << " m\nduration: " << (end - start)
              << " s\n"
              << scanText(st);
  }
  return kExitOk;
}

int bagInfo(const std::string& path, const std::string& topic, bool json) {
  if (isCarmen(path)) return carmenInfo(path, json);
  auto info = inspectBag(path, topic);
  if (!info) return reportStatus(info.status());
  const double duration = static_cast<double>(info->end_ns - info->start_ns) * 1e-9;
  if (json) {
    std::ostringstream o;
    o.precision(17);
    o << "{\"path\": " << jsonString(path) << ", \"storage\": \"" << storageName(info->storage)
      << "\", \"files\": [";
    for (size_t i = 0; i < info->files.size(); ++i) o << (i ? ", " : "") << jsonString(info->files[i]);
    o << "], \"metadata_version\": " << info->metadata_version
      << ", \"reindexed\": " << (info->reindexed ? "true" : "false")
      << ", \"compression\": {\"compressed_files\": " << info->compression.compressed_files
      << ", \"compressed_messages\": " << info->compression.compressed_messages << ", \"mcap_chunks\": {";
    bool first_chunk = true;
    for (const auto& [compression, n] : info->compression.mcap_chunks) {
      o << (first_chunk ? "" : ", ") << jsonString(compression.empty() ? "none" : compression) << ": " << n;
      first_chunk = false;
    }
    o << "}}"
      << ", \"message_count\": " << info->message_count << ", \"start_ns\": " << info->start_ns
      << ", \"end_ns\": " << info->end_ns << ", \"duration_s\": " << duration << ", \"topics\": [";
    for (size_t i = 0; i < info->topics.size(); ++i) {
      const auto& t = info->topics[i];
      o << (i ? ", " : "") << "{\"name\": " << jsonString(t.topic.name)
        << ", \"type\": " << jsonString(t.topic.type)
        << ", \"serialization_format\": " << jsonString(t.topic.serialization_format)
        << ", \"message_count\": " << t.topic.message_count;
      if (t.scan) o << ", \"scan\": " << scanJson(*t.scan);
      o << "}";
    }
    o << "], \"custom_data\": {";
    bool first = true;
    for (const auto& [key, value] : info->custom_data) {
      o << (first ? "" : ", ") << jsonString(key) << ": " << jsonString(value);
      first = false;
    }
    o << "}, \"notes\": [";
    for (size_t i = 0; i < info->notes.size(); ++i) o << (i ? ", " : "") << jsonString(info->notes[i]);
    o << "]}\n";
    std::cout << o.str();
    return kExitOk;
  }
  std::cout << "bag: " << path << "\nstorage: " << storageName(info->storage)
            << "\nfiles: " << info->files.size() << "\n";
  for (const auto& f : info->files) std::cout << "  " << f << "\n";
  if (info->reindexed)
    std::cout << "metadata: none (no metadata.yaml: index rebuilt from the files)\n";
  else if (info->metadata_version > 0)
    std::cout << "metadata version: " << info->metadata_version << "\n";
  std::cout << compressionText(*info);
  std::printf("messages: %lld\nduration: %.3f s\ntopics: %zu\n", static_cast<long long>(info->message_count),
              duration, info->topics.size());
  std::fflush(stdout);
  for (const auto& t : info->topics) {
    std::cout << "  " << t.topic.name << "  " << (t.topic.type.empty() ? "(no type)" : t.topic.type) << "  "
              << t.topic.message_count << " messages\n";
    if (t.scan) std::cout << scanText(*t.scan);
  }
  if (!info->custom_data.empty()) std::cout << "custom data:\n";
  for (const auto& [key, value] : info->custom_data)
    std::cout << "  " << visibleText(key) << ": " << visibleText(value) << "\n";
  for (const std::string& n : info->notes) std::cout << "note: " << n << "\n";
  return kExitOk;
}

int bagConvert(const std::string& in, const std::string& out, const std::string& storage_name,
               const std::string& compression, bool compression_given) {
  auto reader = BagReader::open(in);
  if (!reader) return reportStatus(reader.status());
  BagStorage storage;
  if (storage_name == "db3" || storage_name == "sqlite3") {
    storage = BagStorage::Sqlite3;
  } else if (storage_name == "mcap") {
    storage = BagStorage::Mcap;
  } else {
    storage = (*reader)->storage() == BagStorage::Mcap ? BagStorage::Sqlite3 : BagStorage::Mcap;
  }
  if (compression_given && storage == BagStorage::Sqlite3)
    return reportStatus(Status::badInput("--compression: applies to MCAP output only; " + out +
                                         " would be a db3 bag, written uncompressed"));
  auto writer = BagWriter::create(out, storage, compression);
  if (!writer) return reportStatus(writer.status());
  (*writer)->setCustomData((*reader)->customData());  // the bag's own notes travel with it
  int64_t total = 0;
  for (const auto& t : (*reader)->topics()) {
    total += t.message_count;
    if (Status s = (*writer)->addTopic(t); !s) return reportStatus(s);
  }
  Progress progress("convert " + in, total);
  BagMessage msg;
  int64_t done = 0;
  while (true) {
    auto got = (*reader)->next(msg);
    if (!got) return reportStatus(got.status());
    if (!*got) break;
    if (Status s = (*writer)->write(msg); !s) return reportStatus(s);
    progress.update(++done);
  }
  if (Status s = (*writer)->close(); !s) return reportStatus(s);
  progress.finish();
  std::cout << "wrote " << out << " (" << storageName(storage) << ", " << done << " messages)\n";
  return kExitOk;
}

class BagCommand : public Command {
 public:
  std::string name() const override { return "bag"; }
  std::string description() const override {
    return "Inspect ROS 2 bags (sqlite3 .db3, MCAP) and CARMEN logs; convert bags between storages";
  }
  void setup(CLI::App& sub) override {
    sub.require_subcommand(1);
    info_ = sub.add_subcommand(
        "info",
        "Storage, files, topics with counts, duration, LaserScan beam counts and "
        "invalid ranges of a bag folder, .db3, .mcap or CARMEN .log / .clf (gzipped or not)");
    info_->add_option("PATH", path_, "bag folder, .db3, .mcap, or CARMEN .log / .clf (gzipped or not)")
        ->required();
    info_->add_option("--topic", topic_, "report only this topic");
    info_->add_flag("--json", json_, "machine-readable output");
    convert_ =
        sub.add_subcommand("convert", "Copy every message of a bag byte for byte into a new bag folder");
    convert_->add_option("IN", in_, "input bag")->required();
    convert_->add_option("OUT", out_, "output bag folder (must not exist)")->required();
    convert_->add_option("--storage", storage_, "db3 or mcap (default: the other storage)")
        ->check(CLI::IsMember({"db3", "sqlite3", "mcap"}));
    convert_
        ->add_option("--compression", compression_,
                     "MCAP chunk compression: none, lz4, zstd (default zstd; refused for a db3 output)")
        ->check(CLI::IsMember({"none", "lz4", "zstd"}));
  }
  int run(CLI::App&) override {
    // The input (and the output) before anything is opened or written (io/OutputPath.hpp).
    PathCheck paths;
    if (info_->parsed()) {
      paths.input("PATH", path_, InputKind::FileOrBag);
      if (Status s = paths.check(); !s) return reportStatus(s);
      return bagInfo(path_, topic_, json_);
    }
    paths.input("IN", in_, InputKind::FileOrBag).output("OUT", out_, OutputKind::NewFolder);
    if (Status s = paths.check(); !s) return reportStatus(s);
    return bagConvert(in_, out_, storage_, compression_, convert_->get_option("--compression")->count() > 0);
  }

 private:
  CLI::App* info_ = nullptr;
  CLI::App* convert_ = nullptr;
  std::string path_, topic_, in_, out_, storage_, compression_ = "zstd";
  bool json_ = false;
};

const bool bag_registered = registerCommand([] { return std::make_unique<BagCommand>(); });

}  // namespace

}  // namespace tread::app
