#include "tread/terrain/TerrainForest.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "tread/io/AtomicFile.hpp"
#include "tread/io/ContentHash.hpp"

namespace tread {
namespace {

// The model file (doc/terrain3d.md): a text header of `key value` lines after the magic line, an empty
// line, then the OpenCV model (its YAML text) of exactly `payload_bytes` bytes with the FNV-1a 64 hash
// `payload_hash`.
constexpr const char* kMagic = "TRDFRST1";
constexpr int kFormatVersion = 1;
constexpr uint64_t kMaxModelBytes = 256ull << 20;
constexpr const char* kNodeName = "opencv_ml_rtrees";
constexpr uint64_t kTrainingSeed = 0x7472656164ull;  // "tread"
constexpr int kOpenCvDepthCap = 25;                  // DTrees::setMaxDepth clamps to it

/// The depth of the deepest node over all trees (a root: 0), walking each tree from its root.
int deepestTree(const cv::ml::DTrees& model) {
  const std::vector<cv::ml::DTrees::Node>& nodes = model.getNodes();
  int deepest = 0;
  std::vector<std::pair<int, int>> stack;  // (node, depth)
  for (int root : model.getRoots()) {
    stack.assign(1, {root, 0});
    while (!stack.empty()) {
      const auto [n, d] = stack.back();
      stack.pop_back();
      if (n < 0 || n >= static_cast<int>(nodes.size())) continue;
      deepest = std::max(deepest, d);
      stack.push_back({nodes[static_cast<size_t>(n)].left, d + 1});
      stack.push_back({nodes[static_cast<size_t>(n)].right, d + 1});
    }
  }
  return deepest;
}

/// One RTrees training at a depth limit, from the fixed seed. @return nullptr when OpenCV fails.
cv::Ptr<cv::ml::RTrees> trainRTrees(const cv::Ptr<cv::ml::TrainData>& data, const ForestParams& p,
                                    int depth_limit) {
  auto m = cv::ml::RTrees::create();
  m->setMaxDepth(depth_limit);
  m->setMinSampleCount(p.min_sample_count);
  m->setActiveVarCount(p.active_vars);
  m->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, p.trees, 0.0));
  m->setCVFolds(0);
  m->setUseSurrogates(false);
  m->setCalculateVarImportance(false);
  // RTrees draws its bootstrap samples and split variables from the thread's cv::theRNG(): seed it so that
  // the same samples always give the same forest, whatever ran before, and restore it afterwards.
  const uint64 saved = cv::theRNG().state;
  cv::theRNG().state = kTrainingSeed;
  // Integer responses are categorical: a classification forest.
  const bool trained = m->train(data);
  cv::theRNG().state = saved;
  return trained ? m : cv::Ptr<cv::ml::RTrees>();
}

}  // namespace

struct TerrainForest::Impl {
  cv::Ptr<cv::ml::RTrees> model;
};

TerrainForest::TerrainForest() : impl_(std::make_unique<Impl>()) {}
TerrainForest::~TerrainForest() = default;
TerrainForest::TerrainForest(TerrainForest&&) noexcept = default;
TerrainForest& TerrainForest::operator=(TerrainForest&&) noexcept = default;

int TerrainForest::classCount() const {
  int n = 0;
  for (bool b : in_use_) n += b;
  return n;
}

int TerrainForest::depth() const {
  return impl_->model ? deepestTree(*impl_->model) : 0;
}

Expected<TerrainForest> TerrainForest::train(std::span<const ForestSample> samples, const ForestParams& p) {
  if (samples.empty()) return Status::badInput("terrain forest: no training samples");
  if (p.trees < 1 || p.trees > 1000 || p.active_vars < 1 || p.active_vars > kTerrainFeatureCount ||
      p.min_sample_count < 1 || p.max_depth < 1 || p.first_depth_limit < 1)
    return Status::badInput(
        "terrain forest: parameters out of range (trees 1..1000, active_vars 1..5, "
        "min_sample_count >= 1, max_depth >= 1, first_depth_limit >= 1)");
  cv::Mat x(static_cast<int>(samples.size()), kTerrainFeatureCount, CV_32F);
  cv::Mat y(static_cast<int>(samples.size()), 1, CV_32S);
  TerrainForest forest;
  for (size_t i = 0; i < samples.size(); ++i) {
    for (int k = 0; k < kTerrainFeatureCount; ++k) {
      const float v = samples[i].f[static_cast<size_t>(k)];
      if (!std::isfinite(v))
        return Status::badInput("terrain forest: sample " + std::to_string(i) + " has a non-finite " +
                                kTerrainFeatureNames[static_cast<size_t>(k)]);
      x.at<float>(static_cast<int>(i), k) = v;
    }
    y.at<int>(static_cast<int>(i)) = static_cast<int>(samples[i].label);
    forest.in_use_[static_cast<size_t>(samples[i].label)] = true;
  }
  if (forest.classCount() < 2)
    return Status::badInput("terrain forest: the samples hold fewer than two classes");
  try {
    auto data = cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y);
    const int limit = std::min(p.max_depth, kOpenCvDepthCap);
    const int first = std::min(p.first_depth_limit, limit);
    cv::Ptr<cv::ml::RTrees> m = trainRTrees(data, p, first);
    // Reaching the first limit means it may have stopped a split: train again at the real limit. Below it,
    // no node was held back by depth, and the same seed grows the same trees at any larger limit.
    if (m && first < limit && deepestTree(*m) >= first) m = trainRTrees(data, p, limit);
    if (!m) return Status::internal("terrain forest: OpenCV training failed");
    forest.impl_->model = m;
  } catch (const cv::Exception& e) {
    return Status::internal(std::string("terrain forest: OpenCV: ") + e.what());
  }
  forest.trees_ = p.trees;
  return forest;
}

void TerrainForest::votes(std::span<const TerrainFeatureVector> f, std::vector<ForestVotes>& out) const {
  out.assign(f.size(), ForestVotes{});
  if (f.empty() || !impl_->model) return;
  const cv::Mat x(static_cast<int>(f.size()), kTerrainFeatureCount, CV_32F,
                  const_cast<float*>(f.front().data()));
  cv::Mat v;
  impl_->model->getVotes(x, v, 0);
  // Row 0: the class labels of the columns; row 1 + i: the votes for sample i.
  for (int c = 0; c < v.cols; ++c) {
    const int cls = v.at<int>(0, c);
    if (cls < 0 || cls >= kTerrainClassCount) continue;
    for (size_t i = 0; i < f.size(); ++i)
      out[i][static_cast<size_t>(cls)] = v.at<int>(static_cast<int>(i) + 1, c);
  }
}

ForestVotes TerrainForest::votes(const TerrainFeatureVector& f) const {
  std::vector<ForestVotes> out;
  votes(std::span<const TerrainFeatureVector>(&f, 1), out);
  return out.front();
}

Status TerrainForest::save(const std::string& path) const {
  if (!impl_->model) return Status::internal(path + ": no trained forest to save");
  std::string payload;
  try {
    cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << kNodeName << "{";
    impl_->model->write(fs);
    fs << "}";
    payload = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    return Status::internal(path + ": OpenCV could not serialise the forest: " + e.what());
  }
  std::ostringstream head;
  head << kMagic << "\nformat_version " << kFormatVersion << "\ntrees " << trees_ << "\nclasses";
  for (int c = 0; c < kTerrainClassCount; ++c)
    if (in_use_[static_cast<size_t>(c)]) head << ' ' << terrainClassName(static_cast<TerrainClass>(c));
  head << "\nfeatures";
  for (const char* n : kTerrainFeatureNames) head << ' ' << n;
  head << "\npayload_bytes " << payload.size() << "\npayload_hash " << contentHash(payload) << "\n\n";
  return writeFileAtomic(path, head.str() + payload);
}

Expected<TerrainForest> TerrainForest::load(const std::string& path) {
  auto bytes = readFile(path, kMaxModelBytes);
  if (!bytes) return bytes.status();
  const std::string& s = *bytes;
  const auto bad = [&](const std::string& why) { return Status::badInput(path + ": " + why); };
  const size_t end = s.find("\n\n");
  if (s.rfind(std::string(kMagic) + "\n", 0) != 0 || end == std::string::npos)
    return bad("not a terrain forest model (no " + std::string(kMagic) + " header)");
  std::istringstream head(s.substr(0, end));
  std::string line;
  std::getline(head, line);  // the magic
  int version = -1, trees = -1;
  long long payload_bytes = -1;
  std::string hash;
  std::array<bool, kTerrainClassCount> in_use{};
  std::string features;
  while (std::getline(head, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format_version") {
      ls >> version;
    } else if (key == "trees") {
      ls >> trees;
    } else if (key == "classes") {
      std::string name;
      while (ls >> name) {
        const auto c = terrainClassFromName(name);
        if (!c) return bad("unknown terrain class '" + name + "' in the header");
        in_use[static_cast<size_t>(*c)] = true;
      }
    } else if (key == "features") {
      std::getline(ls, features);
    } else if (key == "payload_bytes") {
      ls >> payload_bytes;
    } else if (key == "payload_hash") {
      ls >> hash;
    } else {
      return bad("unknown header key '" + key + "'");
    }
    if (ls.fail() && key != "features" && key != "classes")
      return bad("bad value of header key '" + key + "'");
  }
  if (version != kFormatVersion)
    return bad("forest model format version " + std::to_string(version) + ", this tread reads version " +
               std::to_string(kFormatVersion));
  std::string expected_features;
  for (const char* n : kTerrainFeatureNames) expected_features += std::string(" ") + n;
  if (features != expected_features)
    return bad("the model's features are '" + features + "', expected '" + expected_features.substr(1) + "'");
  if (trees < 1 || trees > 1000) return bad("trees must be in 1..1000");
  const std::string payload = s.substr(end + 2);
  if (payload_bytes < 0 || static_cast<unsigned long long>(payload_bytes) != payload.size())
    return bad("truncated or extended: payload of " + std::to_string(payload.size()) +
               " bytes, header says " + std::to_string(payload_bytes));
  if (contentHash(payload) != hash) return bad("payload hash mismatch (the file was altered)");
  TerrainForest forest;
  try {
    cv::FileStorage fs(payload, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    const cv::FileNode node = fs[kNodeName];
    if (node.empty()) return bad("no OpenCV forest in the payload");
    auto m = cv::ml::RTrees::create();
    m->read(node);
    if (!m->isTrained() || !m->isClassifier() || m->getVarCount() != kTerrainFeatureCount)
      return bad("the payload is not a trained 5-feature classification forest");
    forest.impl_->model = m;
  } catch (const cv::Exception& e) {
    return bad(std::string("OpenCV cannot read the forest: ") + e.what());
  }
  forest.trees_ = trees;
  forest.in_use_ = in_use;
  if (forest.classCount() < 2) return bad("the header names fewer than two classes");
  // The classes the trees vote for must be those the header names.
  const ForestVotes v = forest.votes(TerrainFeatureVector{});
  int sum = 0;
  for (int c = 0; c < kTerrainClassCount; ++c) {
    sum += v[static_cast<size_t>(c)];
    if (v[static_cast<size_t>(c)] > 0 && !in_use[static_cast<size_t>(c)])
      return bad("the trees vote for a class the header does not name");
  }
  if (sum != trees)
    return bad("the model holds " + std::to_string(sum) + " trees, the header says " + std::to_string(trees));
  return forest;
}

}  // namespace tread
