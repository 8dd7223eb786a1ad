// Harness: the beam table files (.tbt: truth/labels, predictions, features; io/BeamTableFile.hpp) and, for an
// input starting with its magic TRDSMPL1, the samples file (io/SamplesFile.hpp).
// Promise: readBeamTable returns a table or a refusal (BadInput, NotFound) naming the file, never an
// exception; a table has beam_count in [0, 100000], every record one column per header column of beam_count
// values, and unique stamps; writeBeamTable of a table reads back equal (records bit for bit, the header's
// strings when they are valid UTF-8, see isValidUtf8); readPredictions /
// readFeaturesFile (by the table's kind) and readSamplesFile return a value or such a refusal.
#include <cstring>

#include "FuzzSupport.hpp"
#include "tread/core/Limits.hpp"
#include "tread/io/BeamTableFile.hpp"
#include "tread/io/FeaturesFile.hpp"
#include "tread/io/PredictionsFile.hpp"
#include "tread/io/SamplesFile.hpp"

namespace {

using namespace tread;

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

void checkTable(const BeamTable& t, const std::string& path) {
  if (t.header.beam_count < 0 || t.header.beam_count > kMaxBeamCount)
    fuzz::fail("readBeamTable: beam_count " + std::to_string(t.header.beam_count));
  for (const auto& r : t.records) {
    if (r.columns.size() != t.header.columns.size()) fuzz::fail("readBeamTable: a record's column count");
    for (const auto& c : r.columns)
      if (static_cast<int>(c.size()) != t.header.beam_count) fuzz::fail("readBeamTable: a column's length");
  }
  if (t.by_stamp.size() != t.records.size()) fuzz::fail("readBeamTable: stamps are not unique");
  const std::string copy = (fuzz::scratchDir() / "copy.tbt").string();
  if (Status s = writeBeamTable(copy, t); !s) fuzz::fail("writeBeamTable of a table read: " + s.message());
  auto again = readBeamTable(copy);
  if (!again) fuzz::fail("writeBeamTable wrote a table readBeamTable refuses: " + again.status().message());
  const BeamTableHeader &a = t.header, &b = again->header;
  bool utf8 = isValidUtf8(a.kind);
  for (const auto& c : a.columns) utf8 = utf8 && isValidUtf8(c.name);
  for (const auto& [k, v] : a.meta) utf8 = utf8 && isValidUtf8(k) && isValidUtf8(v);
  if (a.beam_count != b.beam_count || a.columns.size() != b.columns.size() ||
      (utf8 && (a.kind != b.kind || a.meta != b.meta)))
    fuzz::fail("writeBeamTable: the header does not read back equal (" + path + ")");
  for (size_t c = 0; c < a.columns.size(); ++c)
    if ((utf8 && a.columns[c].name != b.columns[c].name) || a.columns[c].type != b.columns[c].type)
      fuzz::fail("writeBeamTable: column " + std::to_string(c) + " does not read back equal");
  if (again->records.size() != t.records.size()) fuzz::fail("writeBeamTable: the record count changed");
  for (size_t k = 0; k < t.records.size(); ++k) {
    if (t.records[k].stamp_ns != again->records[k].stamp_ns) fuzz::fail("writeBeamTable: a stamp changed");
    for (size_t c = 0; c < a.columns.size(); ++c)
      if (!sameBits(t.records[k].columns[c], again->records[k].columns[c]))
        fuzz::fail("writeBeamTable: record " + std::to_string(k) + " column " + std::to_string(c) +
                   " changed");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz::writeInput({data, size}, "input.tbt");
  if (size >= 8 && std::memcmp(data, "TRDSMPL1", 8) == 0) {
    if (auto s = readSamplesFile(path); !s) fuzz::checkRefusal(s.status(), "readSamplesFile", path);
    return 0;
  }
  auto table = readBeamTable(path);
  if (!table) {
    fuzz::checkRefusal(table.status(), "readBeamTable", path);
    return 0;
  }
  checkTable(*table, path);
  if (table->header.kind == "predictions") {
    if (auto p = readPredictions(path); !p) fuzz::checkRefusal(p.status(), "readPredictions", path);
  } else if (table->header.kind == kFeaturesKind) {
    if (auto f = readFeaturesFile(path); !f) fuzz::checkRefusal(f.status(), "readFeaturesFile", path);
  }
  return 0;
}
