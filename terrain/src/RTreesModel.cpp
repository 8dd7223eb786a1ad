#include "RTreesModel.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "tread/core/JoinedText.hpp"
#include "tread/io/AtomicFile.hpp"
#include "tread/io/ContentHash.hpp"

namespace tread::detail {
namespace {

// The model file (doc/terrain3d.md): a text header of `key value` lines after the magic line, an empty
// line, then the OpenCV model (its YAML text) of exactly `payload_bytes` bytes with the FNV-1a 64 hash
// `payload_hash`.
constexpr int kFormatVersion = 1;
constexpr uint64_t kMaxModelBytes = 256ull << 20;
constexpr const char* kNodeName = "opencv_ml_rtrees";
constexpr uint64_t kTrainingSeed = 0x7472656164ull;  // "tread"
constexpr int kOpenCvDepthCap = 25;                  // DTrees::setMaxDepth clamps to it
constexpr int kMaxClassId = 254;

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

struct RTreesModel::Impl {
  cv::Ptr<cv::ml::RTrees> model;
};

RTreesModel::RTreesModel() : impl_(std::make_unique<Impl>()) {}
RTreesModel::~RTreesModel() = default;
RTreesModel::RTreesModel(RTreesModel&&) noexcept = default;
RTreesModel& RTreesModel::operator=(RTreesModel&&) noexcept = default;

int RTreesModel::depth() const {
  return impl_->model ? deepestTree(*impl_->model) : 0;
}

Expected<RTreesModel> RTreesModel::train(std::span<const float> x, std::span<const int> y,
                                         std::span<const std::string> feature_names, const ForestParams& p,
                                         const std::string& kind) {
  const int cols = static_cast<int>(feature_names.size());
  if (y.empty()) return Status::badInput(kind + ": no training samples");
  if (cols < 1 || x.size() != y.size() * static_cast<size_t>(cols))
    return Status::internal(kind + ": the feature matrix does not match the samples");
  if (p.trees < 1 || p.trees > 1000 || p.active_vars < 1 || p.active_vars > cols || p.min_sample_count < 1 ||
      p.max_depth < 1 || p.first_depth_limit < 1)
    return Status::badInput(kind + ": parameters out of range (trees 1..1000, active_vars 1.." +
                            std::to_string(cols) +
                            ", min_sample_count >= 1, max_depth >= 1, first_depth_limit >= 1)");
  const int rows = static_cast<int>(y.size());
  cv::Mat xm(rows, cols, CV_32F);
  cv::Mat ym(rows, 1, CV_32S);
  std::set<int> classes;
  for (int i = 0; i < rows; ++i) {
    for (int k = 0; k < cols; ++k) {
      const float v = x[static_cast<size_t>(i) * static_cast<size_t>(cols) + static_cast<size_t>(k)];
      if (!std::isfinite(v))
        return Status::badInput(kind + ": sample " + std::to_string(i) + " has a non-finite " +
                                feature_names[static_cast<size_t>(k)]);
      xm.at<float>(i, k) = v;
    }
    const int c = y[static_cast<size_t>(i)];
    if (c < 0 || c > kMaxClassId) return Status::internal(kind + ": class id out of range");
    ym.at<int>(i) = c;
    classes.insert(c);
  }
  if (classes.size() < 2) return Status::badInput(kind + ": the samples hold fewer than two classes");
  RTreesModel forest;
  try {
    auto data = cv::ml::TrainData::create(xm, cv::ml::ROW_SAMPLE, ym);
    const int limit = std::min(p.max_depth, kOpenCvDepthCap);
    const int first = std::min(p.first_depth_limit, limit);
    cv::Ptr<cv::ml::RTrees> m = trainRTrees(data, p, first);
    // Reaching the first limit means it may have stopped a split: train again at the real limit. Below it,
    // no node was held back by depth, and the same seed grows the same trees at any larger limit.
    if (m && first < limit && deepestTree(*m) >= first) m = trainRTrees(data, p, limit);
    if (!m) return Status::internal(kind + ": OpenCV training failed");
    forest.impl_->model = m;
  } catch (const cv::Exception& e) {
    return Status::internal(kind + ": OpenCV: " + e.what());
  }
  forest.header_.trees = p.trees;
  forest.header_.classes.assign(classes.begin(), classes.end());
  forest.header_.feature_names.assign(feature_names.begin(), feature_names.end());
  return forest;
}

void RTreesModel::votes(std::span<const float> x, int max_class, std::vector<int>& out) const {
  const size_t stride = static_cast<size_t>(max_class) + 1;
  const size_t cols = static_cast<size_t>(features());
  const size_t rows = cols ? x.size() / cols : 0;
  out.assign(rows * stride, 0);
  if (rows == 0 || !impl_->model) return;
  const cv::Mat xm(static_cast<int>(rows), static_cast<int>(cols), CV_32F, const_cast<float*>(x.data()));
  cv::Mat v;
  impl_->model->getVotes(xm, v, 0);
  // Row 0: the class labels of the columns; row 1 + i: the votes for sample i.
  for (int c = 0; c < v.cols; ++c) {
    const int cls = v.at<int>(0, c);
    if (cls < 0 || cls > max_class) continue;
    for (size_t i = 0; i < rows; ++i)
      out[i * stride + static_cast<size_t>(cls)] = v.at<int>(static_cast<int>(i) + 1, c);
  }
}

Status RTreesModel::save(const std::string& path, const std::string& magic,
                         const std::function<std::string(int)>& class_name) const {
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
  head << magic << "\nformat_version " << kFormatVersion << "\ntrees " << header_.trees << "\nclasses";
  for (int c : header_.classes) head << ' ' << class_name(c);
  head << "\nfeatures";
  for (const auto& n : header_.feature_names) head << ' ' << n;
  head << "\npayload_bytes " << payload.size() << "\npayload_hash " << contentHash(payload) << "\n\n";
  return writeFileAtomic(path, head.str() + payload);
}

Expected<RTreesModel> RTreesModel::load(const std::string& path, const std::string& magic,
                                        const std::string& kind,
                                        const std::function<std::optional<int>(const std::string&)>& class_id,
                                        std::span<const std::string> expected_features) {
  auto bytes = readFile(path, kMaxModelBytes);
  if (!bytes) return bytes.status();
  const std::string& s = *bytes;
  const auto bad = [&](const std::string& why) { return Status::badInput(path + ": " + why); };
  const size_t end = s.find("\n\n");
  if (s.rfind(magic + "\n", 0) != 0 || end == std::string::npos)
    return bad("not a " + kind + " model (no " + magic + " header)");
  std::istringstream head(s.substr(0, end));
  std::string line;
  std::getline(head, line);  // the magic
  int version = -1;
  long long payload_bytes = -1;
  std::string hash;
  RTreesModel forest;
  RTreesHeader& h = forest.header_;
  h.trees = -1;
  std::set<int> classes;
  while (std::getline(head, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format_version") {
      ls >> version;
    } else if (key == "trees") {
      ls >> h.trees;
    } else if (key == "classes") {
      std::string name;
      while (ls >> name) {
        const auto c = class_id(name);
        if (!c) return bad("unknown class '" + name + "' in the header");
        classes.insert(*c);
      }
    } else if (key == "features") {
      std::string name;
      while (ls >> name) h.feature_names.push_back(name);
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
  if (!expected_features.empty() && joinedText(h.feature_names, " ") != joinedText(expected_features, " "))
    return bad("the model's features are '" + joinedText(h.feature_names, " ") + "', expected '" +
               joinedText(expected_features, " ") + "'");
  if (h.feature_names.empty()) return bad("the header names no features");
  if (h.trees < 1 || h.trees > 1000) return bad("trees must be in 1..1000");
  const std::string payload = s.substr(end + 2);
  if (payload_bytes < 0 || static_cast<unsigned long long>(payload_bytes) != payload.size())
    return bad("truncated or extended: payload of " + std::to_string(payload.size()) +
               " bytes, header says " + std::to_string(payload_bytes));
  if (contentHash(payload) != hash) return bad("payload hash mismatch (the file was altered)");
  try {
    cv::FileStorage fs(payload, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    const cv::FileNode node = fs[kNodeName];
    if (node.empty()) return bad("no OpenCV forest in the payload");
    auto m = cv::ml::RTrees::create();
    m->read(node);
    if (!m->isTrained() || !m->isClassifier() || m->getVarCount() != forest.features())
      return bad("the payload is not a trained " + std::to_string(forest.features()) +
                 "-feature classification forest");
    forest.impl_->model = m;
  } catch (const cv::Exception& e) {
    return bad(std::string("OpenCV cannot read the forest: ") + e.what());
  }
  h.classes.assign(classes.begin(), classes.end());
  if (h.classes.size() < 2) return bad("the header names fewer than two classes");
  // The classes the trees vote for must be those the header names.
  const int max_class = h.classes.back();
  std::vector<float> zero(static_cast<size_t>(forest.features()), 0.0f);
  std::vector<int> v;
  forest.votes(zero, kMaxClassId, v);
  int sum = 0;
  for (int c = 0; c <= kMaxClassId; ++c) {
    sum += v[static_cast<size_t>(c)];
    if (v[static_cast<size_t>(c)] > 0 && (c > max_class || !classes.count(c)))
      return bad("the trees vote for a class the header does not name");
  }
  if (sum != h.trees)
    return bad("the model holds " + std::to_string(sum) + " trees, the header says " +
               std::to_string(h.trees));
  return forest;
}

}  // namespace tread::detail
