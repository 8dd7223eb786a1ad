#include "tread/svdd/SvddModel.hpp"

#include "tread/core/NumberText.hpp"

#include <svm.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

namespace tread {

using SvMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Dense support vectors and the quantities of eq. 8, plus a libsvm svm_model that points into them (so
/// libsvmDecision runs libsvm's own code on the same numbers). Built in place and never moved.
struct SvddModel::Impl {
  SvddParams params;
  int dims = 0;
  SvMatrix sv;               ///< support vectors, one per row
  Eigen::VectorXd coef;      ///< a_i (libsvm's sv_coef), > 0, summing to nu * l
  Eigen::VectorXd beta;      ///< a_i / sum(a): the paper's alpha_i of eq. 8
  Eigen::VectorXd sv_norm2;  ///< |x_i|^2, for the blocked kernel of scoreRows
  double rho = 0.0, sum_coef = 0.0;
  double beta_quad = 0.0;  ///< sum_ij beta_i beta_j K(x_i, x_j), the last term of eq. 8
  double radius2 = 0.0;    ///< R^2
  /// The highest score (centreDepth()), found on first use: the selection's cross-validation trains
  /// hundreds of models that never need it.
  mutable std::once_flag centre_once;
  mutable double centre_depth = 0.0;

  std::vector<svm_node> nodes;  ///< libsvm view: dims + 1 nodes per support vector (index -1 ends each)
  std::vector<svm_node*> sv_rows;
  double* coef_row = nullptr;
  double rho_value = 0.0;
  svm_model view{};

  void finish();
  /// The highest score: mean-shift on sum_i beta_i K(z, x_i) from the weighted mean and from up to
  /// kModeStarts support vectors, each climb ending on a mode.
  double deepestScore() const;
  /// sum_i w_i K(z, x_i) over the support vectors.
  double kernelSum(const double* z, const Eigen::VectorXd& weights) const;
  /// The paper's eq. 8 form R^2 - F(z) (SvddModel::score).
  double score(const double* z) const;
};

namespace {

/// Rows per block of scoreRows: a block's kernel matrix (rows x SVs) stays in cache for typical SV counts.
constexpr Eigen::Index kScoreBlockRows = 512;
/// Largest model file load() reads [bytes]; a boundary of 10^5 2-D support vectors is about 6 MB.
constexpr std::uintmax_t kMaxModelFileBytes = 512u << 20;

void silentPrint(const char*) {}

/// libsvm prints its progress through one global function pointer: set it once, before any thread trains.
void silenceLibsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function(&silentPrint); });
}

double rbf(const double* a, const double* b, int dims, double gamma) {
  double d2 = 0.0;
  for (int k = 0; k < dims; ++k) {
    const double t = a[k] - b[k];
    d2 += t * t;
  }
  return std::exp(-gamma * d2);
}

svm_parameter oneClassParameter(const SvddParams& params, Eigen::Index rows) {
  svm_parameter p{};
  p.svm_type = ONE_CLASS;
  p.kernel_type = RBF;
  p.gamma = params.gamma;
  p.nu = params.nu;
  // The kernel cache holds float columns; the whole matrix for 4000 rows is 64 MB. Two trainings run at once.
  const double full_mb = static_cast<double>(rows) * static_cast<double>(rows) * 4.0 / 1e6;
  p.cache_size = std::min(100.0, full_mb + 1.0);
  p.eps = 1e-3;  // libsvm's default stopping tolerance on the KKT gap
  p.C = 1.0;
  p.shrinking = 1;
  return p;
}

}  // namespace

void SvddModel::Impl::finish() {
  const auto n = sv.rows();
  sum_coef = coef.sum();
  beta = coef / sum_coef;
  sv_norm2 = sv.rowwise().squaredNorm();
  beta_quad = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      beta_quad += beta(i) * beta(j) * rbf(sv.row(i).data(), sv.row(j).data(), dims, params.gamma);
  // eq. 8 with libsvm's solution: R^2 = F at any margin SV, which gives 1 + sum beta beta K - 2 rho / sum(a).
  radius2 = 1.0 + beta_quad - 2.0 * rho / sum_coef;

  nodes.resize(static_cast<size_t>(n * (dims + 1)));
  sv_rows.resize(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    svm_node* row = &nodes[static_cast<size_t>(i * (dims + 1))];
    for (int k = 0; k < dims; ++k) row[k] = {k + 1, sv(i, k)};
    row[dims] = {-1, 0.0};
    sv_rows[static_cast<size_t>(i)] = row;
  }
  coef_row = coef.data();
  rho_value = rho;
  view.param = oneClassParameter(params, 0);
  view.nr_class = 2;
  view.l = static_cast<int>(n);
  view.SV = sv_rows.data();
  view.sv_coef = &coef_row;
  view.rho = &rho_value;
  view.free_sv = 0;
}

Expected<SvddModel> SvddModel::train(const Eigen::MatrixXd& scaled, const SvddParams& params) {
  if (scaled.rows() < 2)
    return Status::badInput("need at least 2 samples to train a boundary, got " +
                            std::to_string(scaled.rows()));
  if (scaled.cols() < 1) return Status::badInput("samples have no features");
  if (!scaled.allFinite()) return Status::badInput("a training sample is NaN or infinite");
  if (!std::isfinite(params.gamma) || !(params.gamma > 0.0))
    return Status::badInput("gamma must be finite and > 0, got " + roundTripText(params.gamma));
  if (!(params.nu > 0.0 && params.nu <= 1.0))
    return Status::badInput("nu must be in (0, 1], got " + roundTripText(params.nu));
  silenceLibsvm();

  const auto rows = scaled.rows();
  const int dims = static_cast<int>(scaled.cols());
  std::vector<svm_node> x_nodes(static_cast<size_t>(rows * (dims + 1)));
  std::vector<svm_node*> x_rows(static_cast<size_t>(rows));
  std::vector<double> y(static_cast<size_t>(rows), 1.0);
  for (Eigen::Index i = 0; i < rows; ++i) {
    svm_node* row = &x_nodes[static_cast<size_t>(i * (dims + 1))];
    for (int k = 0; k < dims; ++k) row[k] = {k + 1, scaled(i, k)};
    row[dims] = {-1, 0.0};
    x_rows[static_cast<size_t>(i)] = row;
  }
  svm_problem problem{static_cast<int>(rows), y.data(), x_rows.data()};
  const svm_parameter parameter = oneClassParameter(params, rows);
  if (const char* err = svm_check_parameter(&problem, &parameter)) return Status::badInput(err);
  svm_model* trained = svm_train(&problem, &parameter);
  if (trained == nullptr || trained->l < 1) {
    if (trained) svm_free_and_destroy_model(&trained);
    return Status::internal("libsvm returned no support vectors");
  }

  auto impl = std::make_shared<Impl>();
  impl->params = params;
  impl->dims = dims;
  impl->sv = SvMatrix::Zero(trained->l, dims);
  impl->coef.resize(trained->l);
  for (int i = 0; i < trained->l; ++i) {
    for (const svm_node* node = trained->SV[i]; node->index != -1; ++node)
      impl->sv(i, node->index - 1) = node->value;
    impl->coef(i) = trained->sv_coef[0][i];
  }
  impl->rho = trained->rho[0];
  svm_free_and_destroy_model(&trained);  // its SVs point into x_nodes (free_sv = 0): nothing else to free
  impl->finish();
  return SvddModel(std::move(impl));
}

double SvddModel::Impl::kernelSum(const double* z, const Eigen::VectorXd& weights) const {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < sv.rows(); ++i)
    sum += weights(i) * rbf(z, sv.row(i).data(), dims, params.gamma);
  return sum;
}

double SvddModel::Impl::deepestScore() const {
  // score(z) = R^2 - 1 - beta_quad + 2 sum_i beta_i K(z, x_i): its maxima are the modes of a kernel density
  // with weights beta, which mean-shift climbs (z <- sum_i w_i x_i / sum_i w_i, w_i = beta_i K(z, x_i)).
  // A wide kernel has one mode near the weighted mean; a narrow one several, near clusters of support
  // vectors.
  constexpr Eigen::Index kModeStarts = 64;
  constexpr int kMaxSteps = 50;
  const Eigen::Index n = sv.rows();
  std::vector<Eigen::VectorXd> starts = {sv.transpose() * beta};
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / kModeStarts);
  for (Eigen::Index i = 0; i < n; i += stride) starts.push_back(sv.row(i).transpose());
  double deepest = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd w(n);
  for (Eigen::VectorXd z : starts) {
    for (int step = 0; step < kMaxSteps; ++step) {
      for (Eigen::Index i = 0; i < n; ++i)
        w(i) = beta(i) * rbf(z.data(), sv.row(i).data(), dims, params.gamma);
      const double total = w.sum();
      if (!(total > 0.0)) break;
      const Eigen::VectorXd next = sv.transpose() * w / total;
      const double moved = (next - z).norm();
      z = next;
      if (moved < 1e-9) break;
    }
    deepest = std::max(deepest, score(z.data()));
  }
  return deepest;
}

double SvddModel::decisionValue(const double* z) const {
  return impl_->kernelSum(z, impl_->coef) - impl_->rho;
}

double SvddModel::Impl::score(const double* z) const {
  const double cross = kernelSum(z, beta);             // sum_i beta_i K(z, x_i)
  const double f_eq8 = 1.0 - 2.0 * cross + beta_quad;  // eq. 8, with K(z, z) = 1
  return radius2 - f_eq8;
}

double SvddModel::score(const double* z) const {
  return impl_->score(z);
}

void SvddModel::scoreRows(const Eigen::MatrixXd& Z, Eigen::VectorXd& out) const {
  const Impl& m = *impl_;
  out.resize(Z.rows());
  Eigen::MatrixXd d2;
  for (Eigen::Index start = 0; start < Z.rows(); start += kScoreBlockRows) {
    const Eigen::Index n = std::min(kScoreBlockRows, Z.rows() - start);
    const auto block = Z.middleRows(start, n);
    // |z - x|^2 = |z|^2 + |x|^2 - 2 z.x: one matrix product per block instead of a loop per pair.
    d2.noalias() = -2.0 * block * m.sv.transpose();
    d2.colwise() += block.rowwise().squaredNorm();
    d2.rowwise() += m.sv_norm2.transpose();
    const Eigen::VectorXd cross = (-m.params.gamma * d2.array().max(0.0)).exp().matrix() * m.beta;
    out.segment(start, n) = (m.radius2 - (1.0 + m.beta_quad)) + 2.0 * cross.array();
  }
}

double SvddModel::libsvmDecision(const double* z) const {
  const Impl& m = *impl_;
  std::vector<svm_node> x(static_cast<size_t>(m.dims + 1));
  for (int k = 0; k < m.dims; ++k) x[static_cast<size_t>(k)] = {k + 1, z[k]};
  x[static_cast<size_t>(m.dims)] = {-1, 0.0};
  double value = 0.0;
  svm_predict_values(&m.view, x.data(), &value);
  return value;
}

double SvddModel::radiusSquared() const {
  return impl_->radius2;
}
double SvddModel::centreDepth() const {
  const Impl& m = *impl_;
  std::call_once(m.centre_once, [&m] { m.centre_depth = m.deepestScore(); });
  return m.centre_depth;
}
double SvddModel::rho() const {
  return impl_->rho;
}
double SvddModel::sumCoefficients() const {
  return impl_->sum_coef;
}
int SvddModel::supportVectorCount() const {
  return static_cast<int>(impl_->sv.rows());
}
int SvddModel::dimension() const {
  return impl_->dims;
}
const SvddParams& SvddModel::params() const {
  return impl_->params;
}

// ---- libsvm's text model format -------------------------------------------------------------------------

Status SvddModel::save(const std::string& path) const {
  const Impl& m = *impl_;
  std::ostringstream text;
  text << "svm_type one_class\nkernel_type rbf\ngamma " << roundTripText(m.params.gamma)
       << "\nnr_class 2\ntotal_sv " << m.sv.rows() << "\nrho " << roundTripText(m.rho) << "\nSV\n";
  for (Eigen::Index i = 0; i < m.sv.rows(); ++i) {
    text << roundTripText(m.coef(i));
    for (int k = 0; k < m.dims; ++k) text << ' ' << (k + 1) << ':' << roundTripText(m.sv(i, k));
    text << '\n';
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::ioError(path + ": cannot open for writing");
  const std::string bytes = text.str();
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return Status::ioError(path + ": write failed");
  return Status::ok();
}

namespace {

/// What load() reads before libsvm sees the file.
struct ParsedModel {
  double gamma = 0.0, rho = 0.0;
  int total_sv = 0;
  SvMatrix sv;
  Eigen::VectorXd coef;
};

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

bool parseDouble(std::string_view s, double& out) {
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size() && std::isfinite(out);
}

bool parseInt(std::string_view s, int& out) {
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

/// Thrown inside the parser only; load() turns it into BadInput naming the file.
struct FormatError {
  std::string what;
};

/// Text from the file as it may appear in a one-line message: printable ASCII, at most 40 characters.
std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return s.size() > 40 ? out + "..." : out;
}

[[noreturn]] void fail(size_t line_no, const std::string& what) {
  throw FormatError{"line " + std::to_string(line_no) + ": " + what};
}

double headerNumber(const std::vector<std::string_view>& t, size_t line_no) {
  double v = 0.0;
  if (t.size() != 2 || !parseDouble(t[1], v)) fail(line_no, std::string(t[0]) + " needs one finite number");
  return v;
}

/// Reads the header up to "SV"; returns the index of the first SV line.
size_t parseHeader(const std::vector<std::string_view>& lines, ParsedModel& model) {
  bool type = false, kernel = false, gamma = false, nr_class = false, total = false, rho = false;
  for (size_t n = 0; n < lines.size(); ++n) {
    const auto t = tokens(lines[n]);
    const size_t no = n + 1;
    if (t.empty()) fail(no, "empty header line");
    const std::string key(t[0]);
    if (key == "SV") {
      if (t.size() != 1) fail(no, "text after SV");
      if (!(type && kernel && gamma && nr_class && total && rho))
        fail(no, "header lacks one of svm_type, kernel_type, gamma, nr_class, total_sv, rho");
      return n + 1;
    }
    if (key == "svm_type") {
      if (t.size() != 2 || t[1] != "one_class") fail(no, "svm_type is not one_class");
      type = true;
    } else if (key == "kernel_type") {
      if (t.size() != 2 || t[1] != "rbf") fail(no, "kernel_type is not rbf");
      kernel = true;
    } else if (key == "gamma") {
      model.gamma = headerNumber(t, no);
      if (!(model.gamma > 0.0)) fail(no, "gamma must be > 0");
      gamma = true;
    } else if (key == "nr_class") {
      int v = 0;
      if (t.size() != 2 || !parseInt(t[1], v) || v != 2) fail(no, "nr_class must be 2 for a one-class model");
      nr_class = true;
    } else if (key == "total_sv") {
      if (t.size() != 2 || !parseInt(t[1], model.total_sv) || model.total_sv < 1)
        fail(no, "total_sv must be a positive integer");
      total = true;
    } else if (key == "rho") {
      model.rho = headerNumber(t, no);
      rho = true;
    } else if (key != "degree" && key != "coef0") {  // written for other kernels, unused by rbf
      fail(no, "unexpected header key '" + printable(key) + "' for a one-class rbf model");
    }
  }
  fail(lines.size(), "no SV section (truncated?)");
}

void parseSvLine(std::string_view line, size_t no, int dims, Eigen::Index row, ParsedModel& model) {
  const auto t = tokens(line);
  if (t.size() != static_cast<size_t>(dims) + 1)
    fail(no, "support vector has " + std::to_string(t.empty() ? 0 : t.size() - 1) + " values, expected " +
                 std::to_string(dims));
  double coef = 0.0;
  if (!parseDouble(t[0], coef) || !(coef > 0.0)) fail(no, "coefficient is not a finite number > 0");
  model.coef(row) = coef;
  for (int k = 0; k < dims; ++k) {
    const std::string_view pair = t[static_cast<size_t>(k) + 1];
    const size_t colon = pair.find(':');
    int index = 0;
    double value = 0.0;
    if (colon == std::string_view::npos || !parseInt(pair.substr(0, colon), index) ||
        !parseDouble(pair.substr(colon + 1), value))
      fail(no, "'" + printable(pair) + "' is not index:finite_value");
    if (index != k + 1)
      fail(no, "feature index " + std::to_string(index) + ", expected " + std::to_string(k + 1));
    model.sv(row, k) = value;
  }
}

ParsedModel parseModelText(const std::string& text, int dims) {
  if (text.empty()) throw FormatError{"empty file"};
  if (text.back() != '\n') throw FormatError{"the last line has no newline (truncated?)"};
  std::vector<std::string_view> lines;
  for (size_t start = 0; start < text.size();) {
    const size_t end = text.find('\n', start);
    lines.emplace_back(text.data() + start, end - start);
    start = end + 1;
  }
  ParsedModel model;
  const size_t first = parseHeader(lines, model);
  const size_t count = lines.size() - first;
  if (count != static_cast<size_t>(model.total_sv))
    throw FormatError{std::to_string(count) + " support vector lines, total_sv says " +
                      std::to_string(model.total_sv) +
                      (count < static_cast<size_t>(model.total_sv) ? " (truncated?)" : "")};
  model.sv.resize(model.total_sv, dims);
  model.coef.resize(model.total_sv);
  for (size_t i = 0; i < count; ++i)
    parseSvLine(lines[first + i], first + i + 1, dims, static_cast<Eigen::Index>(i), model);
  return model;
}

Expected<std::string> readModelFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::notFound(path + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec)) return Status::badInput(path + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return Status::ioError(path + ": " + ec.message());
  if (size > kMaxModelFileBytes) return Status::badInput(path + ": larger than a boundary model can be");
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<size_t>(size), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(size)))
    return Status::ioError(path + ": read failed");
  return text;
}

}  // namespace

Expected<SvddModel> SvddModel::load(const std::string& path, int expected_dimension) {
  if (expected_dimension < 1) return Status::badInput(path + ": expected dimension must be >= 1");
  auto text = readModelFile(path);
  if (!text) return text.status();
  ParsedModel parsed;
  try {
    parsed = parseModelText(*text, expected_dimension);
  } catch (const FormatError& e) {
    return Status::badInput(path + ": " + e.what);
  }
  // Only a file that passed the checks reaches libsvm; its reading must agree with ours.
  svm_model* loaded = svm_load_model(path.c_str());
  if (loaded == nullptr) return Status::badInput(path + ": libsvm cannot read the model");
  const bool agrees = svm_get_svm_type(loaded) == ONE_CLASS && loaded->l == parsed.total_sv &&
                      loaded->rho[0] == parsed.rho && loaded->param.gamma == parsed.gamma;
  svm_free_and_destroy_model(&loaded);
  if (!agrees)
    return Status::badInput(path + ": libsvm reads the model differently (changed while loading?)");

  auto impl = std::make_shared<Impl>();
  impl->params = {parsed.gamma, std::numeric_limits<double>::quiet_NaN()};  // nu is not in libsvm's format
  impl->dims = expected_dimension;
  impl->sv = std::move(parsed.sv);
  impl->coef = std::move(parsed.coef);
  impl->rho = parsed.rho;
  impl->finish();
  return SvddModel(std::move(impl));
}

}  // namespace tread
