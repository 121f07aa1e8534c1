#include "track/classifier.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <istream>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <ostream>
#include <queue>
#include <random>
#include <sstream>

#include "util/binary_io.h"
#include "util/choices.h"
#include "util/error.h"

// hnswlib 0.6.2 (Debian's libhnswlib-dev, header-only); its own warnings are not ours.
// Its SSE prefetches read the link after a full upper-layer list, 4 bytes
// past that list's malloc (inside the allocator's slack, only to form a
// prefetch address): harmless in practice, an error under
// AddressSanitizer, so the sanitized build uses hnswlib's plain code.
#if defined(__SANITIZE_ADDRESS__)
#define NO_MANUAL_VECTORIZATION
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NO_MANUAL_VECTORIZATION
#endif
#endif
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <hnswlib/hnswlib.h>
#pragma GCC diagnostic pop

namespace sleight {
namespace {

using Eigen::MatrixXf;
using Eigen::VectorXf;

// An orthonormal basis (D x d) of the best d-dimensional subspace through
// the origin for the rows of x (n x D): the top right singular vectors, by
// a randomised range finder (Halko, Martinsson, Tropp 2011) with two power
// iterations; exact enough for the residuals and far cheaper than a full
// SVD of thousands of 1,000-dimensional rows.
MatrixXf TopSubspace(const MatrixXf& x, int d, uint64_t seed) {
  const int n = int(x.rows()), dim = int(x.cols());
  d = std::min({d, n, dim});
  if (d <= 0) return MatrixXf(dim, 0);
  if (n <= 400) {
    // Small groups: the Gram matrix's eigenvectors directly.
    const MatrixXf gram = x * x.transpose();
    Eigen::SelfAdjointEigenSolver<MatrixXf> eig(gram);
    MatrixXf basis(dim, d);
    int kept = 0;
    // Relative cutoff: float noise in a rank-deficient group must not pass
    // for a direction (the basis would not be orthonormal).
    const float floor = 1e-6f * std::max(1e-30f, eig.eigenvalues()(n - 1));
    for (int i = n - 1; i >= 0 && kept < d; --i) {
      const float lambda = eig.eigenvalues()(i);
      if (lambda <= floor) break;
      basis.col(kept++) = x.transpose() * eig.eigenvectors().col(i) / std::sqrt(lambda);
    }
    return basis.leftCols(kept);
  }
  const int l = std::min(d + 8, dim);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal;
  MatrixXf omega(dim, l);
  for (int i = 0; i < omega.size(); ++i) omega.data()[i] = normal(rng);
  MatrixXf y = x * omega;
  for (int q = 0; q < 2; ++q) {
    y = Eigen::HouseholderQR<MatrixXf>(y).householderQ() * MatrixXf::Identity(n, l);
    y = x * (x.transpose() * y);
  }
  const MatrixXf q =
      Eigen::HouseholderQR<MatrixXf>(y).householderQ() * MatrixXf::Identity(n, l);
  const MatrixXf b = q.transpose() * x;  // l x D
  Eigen::SelfAdjointEigenSolver<MatrixXf> eig(b * b.transpose());
  MatrixXf basis(dim, d);
  int kept = 0;
  const float floor = 1e-6f * std::max(1e-30f, eig.eigenvalues()(l - 1));
  for (int i = l - 1; i >= 0 && kept < d; --i) {
    const float lambda = eig.eigenvalues()(i);
    if (lambda <= floor) break;
    basis.col(kept++) = b.transpose() * eig.eigenvectors().col(i) / std::sqrt(lambda);
  }
  return basis.leftCols(kept);
}

// At most `limit` of `members`, evenly spread (deterministic).
std::vector<int> Subsample(const std::vector<int>& members, int limit) {
  if (int(members.size()) <= limit) return members;
  std::vector<int> out(limit);
  for (int i = 0; i < limit; ++i)
    out[i] = members[size_t(double(i) * members.size() / limit)];
  return out;
}

template <typename T>
T GetClassifierValue(std::istream& in, const std::string& source) {
  return GetBinary<T>(in, source, "classifier");
}
void PutFloats(std::ostream& out, const float* data, long n) {
  PutBinary<int64_t>(out, n);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(n * sizeof(float)));
}
// Bytes left in the stream: every count read from a file is checked against
// it before anything is allocated (a crafted file must not exhaust memory).
long Remaining(std::istream& in) {
  const auto here = in.tellg();
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  return here < 0 || end < 0 ? 0 : long(end - here);
}

std::vector<float> GetFloats(std::istream& in, const std::string& source, long limit) {
  const int64_t n = GetClassifierValue<int64_t>(in, source);
  if (n < 0 || n > limit || n > Remaining(in) / long(sizeof(float)))
    throw FileError(source, "corrupt classifier (an array of " + std::to_string(n) + ")");
  std::vector<float> v(n);
  if (!in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(float))))
    throw FileError(source, "truncated classifier");
  return v;
}

}  // namespace

// The HNSW index over the (projected) samples. hnswlib's own loadIndex trusts
// its bytes, so the graph is stored in our format (Write) and checked in
// full (Read) before it is copied into hnswlib's structures: every link in
// range and to a node that has the link's layer, the entry point on the
// top layer, no list longer than hnswlib's room for it.
class Classifier::Graph {
 public:
  // Built by adding the rows in order on one thread: the graph depends only
  // on the samples and the seed (the same inputs give the same model bytes).
  Graph(const FeatureMatrix& samples, const ClassifierOptions& o) : Graph(samples, o, 0) {
    for (long i = 0; i < samples.rows(); ++i)
      index_->addPoint(samples.row(i).data(), hnswlib::labeltype(i));
  }

  // Nearest `k` rows (by hnswlib's search with the options' candidate
  // list), and how many distances it computed.
  std::vector<int> Search(const float* f, int k, long* compared) const {
    const long before = index_->metric_distance_computations;
    auto found = index_->searchKnn(f, size_t(k));
    *compared = index_->metric_distance_computations - before;
    std::vector<int> ids;
    while (!found.empty()) {
      ids.push_back(int(found.top().second));
      found.pop();
    }
    return ids;
  }

  long MemoryBytes() const {
    const auto& h = *index_;
    long bytes =
        long(h.max_elements_ * h.size_data_per_element_) +
        long(h.max_elements_) * long(sizeof(void*) + sizeof(int) + sizeof(std::mutex));
    for (size_t i = 0; i < h.cur_element_count; ++i)
      bytes += long(h.size_links_per_element_) * h.element_levels_[i];
    return bytes + long(h.max_elements_) * 2;  // a visited list
  }

  // Layout: int32 links, int32 entry point, int32 levels[n], int64 words,
  // then per node and layer 0..level: uint32 count, count uint32 neighbours.
  void Write(std::ostream& out) const {
    const auto& h = *index_;
    PutBinary<int32_t>(out, int32_t(h.M_));
    PutBinary<int32_t>(out, int32_t(h.enterpoint_node_));
    std::vector<uint32_t> words;
    for (size_t i = 0; i < h.cur_element_count; ++i) {
      PutBinary<int32_t>(out, h.element_levels_[i]);
      for (int level = 0; level <= h.element_levels_[i]; ++level) {
        hnswlib::linklistsizeint* list =
            h.get_linklist_at_level(hnswlib::tableint(i), level);
        const unsigned short count = h.getListCount(list);
        const auto* ids = reinterpret_cast<const hnswlib::tableint*>(list + 1);
        words.push_back(count);
        words.insert(words.end(), ids, ids + count);
      }
    }
    PutBinary<int64_t>(out, int64_t(words.size()));
    out.write(reinterpret_cast<const char*>(words.data()),
              std::streamsize(words.size() * sizeof(uint32_t)));
  }

  // FileError naming `source` unless the stored graph is one hnswlib can
  // search safely over `samples`.
  static std::shared_ptr<Graph> Read(std::istream& in, const std::string& source,
                                     const FeatureMatrix& samples,
                                     const ClassifierOptions& o) {
    auto corrupt = [&](const std::string& what) {
      return FileError(source, "corrupt classifier (" + what + ")");
    };
    const long n = samples.rows();
    const int links = GetClassifierValue<int32_t>(in, source);
    const int entry = GetClassifierValue<int32_t>(in, source);
    if (links != o.hnsw_links) throw corrupt("graph links");
    if (entry < 0 || entry >= n) throw corrupt("graph entry point");
    if (n > Remaining(in) / 4) throw corrupt("graph levels");
    std::vector<int32_t> levels(n);
    if (!in.read(reinterpret_cast<char*>(levels.data()),
                 std::streamsize(n * sizeof(int32_t))))
      throw FileError(source, "truncated classifier");
    int top = 0;
    for (int32_t level : levels) {
      if (level < 0 || level > 32) throw corrupt("graph level");
      top = std::max(top, level);
    }
    if (levels[entry] != top) throw corrupt("graph entry point below the top layer");
    const int64_t total = GetClassifierValue<int64_t>(in, source);
    if (total < n || total > Remaining(in) / 4) throw corrupt("graph size");
    std::vector<uint32_t> words(total);
    if (!in.read(reinterpret_cast<char*>(words.data()),
                 std::streamsize(total * sizeof(uint32_t))))
      throw FileError(source, "truncated classifier");
    long p = 0;
    for (long i = 0; i < n; ++i)
      for (int level = 0; level <= levels[i]; ++level) {
        if (p >= total) throw corrupt("graph lists");
        const uint32_t count = words[p++];
        if (count > uint32_t(level == 0 ? 2 * links : links) || long(count) > total - p)
          throw corrupt("graph list length");
        for (uint32_t k = 0; k < count; ++k, ++p)
          if (words[p] >= uint64_t(n) || levels[words[p]] < level)
            throw corrupt("graph link");
      }
    if (p != total) throw corrupt("graph lists");
    auto graph = std::shared_ptr<Graph>(new Graph(samples, o, 0));
    graph->Fill(samples, levels, words, entry, top);
    return graph;
  }

 private:
  Graph(const FeatureMatrix& samples, const ClassifierOptions& o, int)
      : space_(size_t(samples.cols())),
        index_(std::make_unique<hnswlib::HierarchicalNSW<float>>(
            &space_, size_t(samples.rows()), size_t(o.hnsw_links),
            size_t(o.hnsw_build_candidates), size_t(o.seed))) {
    index_->setEf(size_t(o.hnsw_search_candidates));
    index_->metric_distance_computations = 0;  // hnswlib leaves its counters unset
    index_->metric_hops = 0;
  }

  // Checked levels and lists into hnswlib's memory, as its loadIndex would.
  void Fill(const FeatureMatrix& samples, const std::vector<int32_t>& levels,
            const std::vector<uint32_t>& words, int entry, int top) {
    auto& h = *index_;
    long p = 0;
    for (size_t i = 0; i < levels.size(); ++i) {
      char* base = h.data_level0_memory_ + i * h.size_data_per_element_;
      std::memset(base, 0, h.size_links_level0_);
      std::memcpy(base + h.offsetData_, samples.row(long(i)).data(), h.data_size_);
      const hnswlib::labeltype label = i;
      std::memcpy(base + h.label_offset_, &label, sizeof label);
      h.element_levels_[i] = levels[i];
      h.linkLists_[i] = nullptr;
      if (levels[i] > 0) {
        h.linkLists_[i] =
            static_cast<char*>(std::calloc(size_t(levels[i]), h.size_links_per_element_));
        if (h.linkLists_[i] == nullptr) throw std::bad_alloc();
      }
      h.cur_element_count = i + 1;  // the destructor frees what is filled so far
      for (int level = 0; level <= levels[i]; ++level) {
        hnswlib::linklistsizeint* list =
            h.get_linklist_at_level(hnswlib::tableint(i), level);
        const uint32_t count = words[p++];
        h.setListCount(list, static_cast<unsigned short>(count));
        std::memcpy(list + 1, &words[p], count * sizeof(uint32_t));
        p += count;
      }
    }
    h.enterpoint_node_ = hnswlib::tableint(entry);
    h.maxlevel_ = top;
  }

 public:
  void SetSearchCandidates(int candidates) { index_->setEf(size_t(candidates)); }

 private:
  hnswlib::L2Space space_;
  std::unique_ptr<hnswlib::HierarchicalNSW<float>> index_;
};

std::vector<float> FeatureProjection::Apply(const float* feature) const {
  const VectorXf f = Eigen::Map<const VectorXf>(feature, mean.size());
  const VectorXf p = basis.transpose() * (f - mean);
  return std::vector<float>(p.data(), p.data() + p.size());
}

namespace {
constexpr NamedChoice<ClassifierMethod> kMethods[] = {
    {ClassifierMethod::kTree, "tree"},
    {ClassifierMethod::kNearest, "nearest"},
    {ClassifierMethod::kHnsw, "hnsw"}};
}  // namespace

ClassifierMethod ParseClassifierMethod(const std::string& name) {
  return ParseChoice<ClassifierMethod>(kMethods, name, "method");
}
const char* ClassifierMethodName(ClassifierMethod method) {
  return ChoiceName<ClassifierMethod>(kMethods, method);
}

void ClassifierOptions::Check() const {
  if (project_dims < 0 || project_dims > 4096)
    throw OptionError("project_dims", "must be 0..4096");
  if (subspace_dims < 1 || subspace_dims > 512)
    throw OptionError("subspace_dims", "must be 1..512");
  if (!(residual_threshold > 0 && residual_threshold < 1))
    throw OptionError("residual_threshold", "must be in (0, 1)");
  if (!(soft_threshold >= 0 && soft_threshold < 1))
    throw OptionError("soft_threshold", "must be in [0, 1)");
  if (search_leaves < 1 || search_leaves > 1024)
    throw OptionError("search_leaves", "must be 1..1024");
  if (neighbours < 1 || neighbours > 255)
    throw OptionError("neighbours", "must be 1..255");
  if (em_iterations < 1 || em_iterations > 1000)
    throw OptionError("em_iterations", "must be 1..1000");
  if (min_leaf < 2) throw OptionError("min_leaf", "must be at least 2");
  if (max_depth < 0 || max_depth > 64) throw OptionError("max_depth", "must be 0..64");
  if (fit_samples < 50) throw OptionError("fit_samples", "must be at least 50");
  if (hnsw_links < 2 || hnsw_links > 128)
    throw OptionError("hnsw_links", "must be 2..128");
  if (hnsw_build_candidates < 8 || hnsw_build_candidates > 4096)
    throw OptionError("hnsw_build_candidates", "must be 8..4096");
  if (hnsw_search_candidates < 1 || hnsw_search_candidates > 4096)
    throw OptionError("hnsw_search_candidates", "must be 1..4096");
}

ClassifierOptions ClassifierOptions::Paper() {
  ClassifierOptions o;
  o.method = ClassifierMethod::kTree;
  o.project_dims = 0;
  return o;
}

std::string ClassifierSummary::ToString() const {
  std::ostringstream s;
  s << samples << " samples of " << dimension << " values";
  if (projected_dimension != dimension)
    s << " (projected to " << projected_dimension << ")";
  if (nodes > 0)
    s << ", tree of " << nodes << " nodes, " << leaves << " leaves, depth " << depth
      << ", " << leaf_members << " leaf members";
  s << ", " << seconds << " s";
  return s.str();
}

double Classifier::Residual(const Node& node, const VectorXf& f) const {
  const double total = f.squaredNorm();
  if (total <= 0) return 0;
  double rest;
  if (node.mean.size() > 0) {
    const VectorXf c = f - node.mean;
    rest = c.squaredNorm() - (node.basis.transpose() * c).squaredNorm();
  } else {
    rest = total - (node.basis.transpose() * f).squaredNorm();
  }
  return std::sqrt(std::max(0.0, rest) / total);
}

Classifier::Node Classifier::FitNode(const std::vector<int>& members) const {
  const std::vector<int> fit = Subsample(members, options_.fit_samples);
  MatrixXf x(fit.size(), samples_.cols());
  for (size_t i = 0; i < fit.size(); ++i) x.row(i) = samples_.row(fit[i]);
  Node node;
  if (options_.centre_subspaces) {
    node.mean = x.colwise().mean().transpose();
    x.rowwise() -= node.mean.transpose();
  }
  node.basis = TopSubspace(x, options_.subspace_dims, options_.seed + members.size());
  return node;
}

// VQPCA with k = 2 (Kambhatla and Leen): start from the two halves along the
// group's principal direction, then alternate fitting each half's subspace
// and moving every sample to the subspace with the smaller residual.
void Classifier::Split(const std::vector<int>& members, std::vector<int>* a,
                       std::vector<int>* b) const {
  const std::vector<int> fit = Subsample(members, options_.fit_samples);
  MatrixXf x(fit.size(), samples_.cols());
  for (size_t i = 0; i < fit.size(); ++i) x.row(i) = samples_.row(fit[i]);
  const VectorXf mean = x.colwise().mean().transpose();
  MatrixXf centred = x.rowwise() - mean.transpose();
  const MatrixXf axis = TopSubspace(centred, 1, options_.seed + 7 * members.size());
  std::vector<int> side(fit.size(), 0);
  if (axis.cols() == 1) {
    VectorXf t = centred * axis.col(0);
    std::vector<float> sorted(t.data(), t.data() + t.size());
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const float median = sorted[sorted.size() / 2];
    for (size_t i = 0; i < fit.size(); ++i) side[i] = t(i) > median ? 1 : 0;
  } else {
    for (size_t i = 0; i < fit.size(); ++i) side[i] = int(i % 2);
  }
  Node nodes[2];
  auto refit = [&] {
    for (int s = 0; s < 2; ++s) {
      std::vector<int> group;
      for (size_t i = 0; i < fit.size(); ++i)
        if (side[i] == s) group.push_back(fit[i]);
      nodes[s] = FitNode(group);
    }
  };
  for (int iteration = 0; iteration < options_.em_iterations; ++iteration) {
    refit();
    int moved = 0, count1 = 0;
    for (size_t i = 0; i < fit.size(); ++i) {
      const VectorXf f = samples_.row(fit[i]).transpose();
      const int s = Residual(nodes[1], f) < Residual(nodes[0], f) ? 1 : 0;
      moved += s != side[i];
      side[i] = s;
      count1 += s;
    }
    if (count1 == 0 || count1 == int(fit.size()))
      break;  // collapsed: the caller makes a leaf
    if (moved == 0) break;
  }
  refit();
  // Every member (not only the fitted ones) to its better subspace; softened,
  // to both when both residuals are small.
  a->clear();
  b->clear();
  for (int m : members) {
    const VectorXf f = samples_.row(m).transpose();
    const double r0 = Residual(nodes[0], f), r1 = Residual(nodes[1], f);
    const double soft = options_.soft_threshold;
    if (soft > 0 && r0 < soft && r1 < soft) {
      a->push_back(m);
      b->push_back(m);
    } else {
      (r1 < r0 ? b : a)->push_back(m);
    }
  }
}

int Classifier::Build(const std::vector<int>& members, int depth) {
  const int index = int(nodes_.size());
  nodes_.push_back(FitNode(members));
  summary_.depth = std::max(summary_.depth, depth);
  double worst = 0;
  for (int m : members)
    worst = std::max(worst, Residual(nodes_[index], samples_.row(m).transpose()));
  std::vector<int> a, b;
  const bool split = worst >= options_.residual_threshold &&
                     int(members.size()) >= options_.min_leaf &&
                     depth < options_.max_depth;
  if (split) Split(members, &a, &b);
  // A split that leaves a side empty, or (softened) gives a side everything, stops.
  if (!split || a.empty() || b.empty() || a.size() == members.size() ||
      b.size() == members.size()) {
    nodes_[index].members = members;
    summary_.leaves++;
    summary_.leaf_members += long(members.size());
    return index;
  }
  const int left = Build(a, depth + 1);
  const int right = Build(b, depth + 1);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

long Classifier::ProjectionSamples(const ClassifierOptions& options) {
  return std::max(options.fit_samples, 4 * options.project_dims);
}

FeatureProjection Classifier::FitProjection(const FeatureMatrix& sample,
                                            const ClassifierOptions& options) {
  options.Check();
  FeatureProjection p;
  if (options.project_dims <= 0 || options.project_dims >= sample.cols() ||
      sample.rows() == 0)
    return p;
  MatrixXf x = sample;
  p.mean = x.colwise().mean().transpose();
  x.rowwise() -= p.mean.transpose();
  p.basis = TopSubspace(x, options.project_dims, options.seed);
  return p;
}

Classifier Classifier::Train(const FeatureMatrix& features,
                             const std::vector<int>& labels,
                             const ClassifierOptions& options) {
  options.Check();
  if (features.rows() == 0) throw OptionError("train: no samples");
  SLEIGHT_ASSERT(long(labels.size()) == features.rows(), "one label per sample");
  const auto start = std::chrono::steady_clock::now();
  FeatureProjection projection;
  FeatureMatrix projected;
  if (options.project_dims > 0 && options.project_dims < features.cols()) {
    std::vector<int> all(features.rows());
    std::iota(all.begin(), all.end(), 0);
    const std::vector<int> fit =
        Subsample(all, int(std::min<long>(ProjectionSamples(options), INT32_MAX)));
    FeatureMatrix x(fit.size(), features.cols());
    for (size_t i = 0; i < fit.size(); ++i) x.row(i) = features.row(fit[i]);
    projection = FitProjection(x, options);
    projected = (features.rowwise() - projection.mean.transpose()) * projection.basis;
  } else {
    projected = features;
  }
  Classifier c = TrainProjected(int(features.cols()), std::move(projection),
                                std::move(projected), labels, options);
  c.summary_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return c;
}

Classifier Classifier::TrainProjected(int dimension, FeatureProjection projection,
                                      FeatureMatrix projected,
                                      const std::vector<int>& labels,
                                      const ClassifierOptions& options) {
  options.Check();
  if (projected.rows() == 0) throw OptionError("train: no samples");
  SLEIGHT_ASSERT(long(labels.size()) == projected.rows(), "one label per sample");
  SLEIGHT_ASSERT(projection.empty() ? projected.cols() == dimension
                                    : projection.mean.size() == dimension &&
                                          projection.basis.rows() == dimension &&
                                          projection.basis.cols() == projected.cols(),
                 "projected features of the projection's dimension");
  const auto start = std::chrono::steady_clock::now();
  Classifier c;
  c.options_ = options;
  c.dimension_ = dimension;
  c.labels_ = labels;
  c.projection_mean_ = std::move(projection.mean);
  c.projection_ = std::move(projection.basis);
  c.samples_ = std::move(projected);
  c.norms2_ = c.samples_.rowwise().squaredNorm();
  if (options.method == ClassifierMethod::kTree) {
    std::vector<int> all(c.samples_.rows());
    std::iota(all.begin(), all.end(), 0);
    c.Build(all, 0);
  } else if (options.method == ClassifierMethod::kHnsw) {
    c.graph_ = std::make_shared<Graph>(c.samples_, options);
  }
  c.summary_.samples = long(c.samples_.rows());
  c.summary_.dimension = c.dimension_;
  c.summary_.projected_dimension = int(c.samples_.cols());
  c.summary_.nodes = int(c.nodes_.size());
  c.summary_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return c;
}

void Classifier::SetSearchCandidates(int candidates) {
  ClassifierOptions o = options_;
  o.hnsw_search_candidates = candidates;
  o.Check();
  options_ = o;
  if (graph_) graph_->SetSearchCandidates(candidates);
}

long Classifier::MemoryBytes() const {
  long bytes = long(sizeof(float)) * (samples_.size() + norms2_.size() +
                                      projection_.size() + projection_mean_.size());
  bytes += long(sizeof(int)) * long(labels_.size());
  for (const Node& node : nodes_)
    bytes += long(sizeof(Node)) +
             long(sizeof(float)) * (node.mean.size() + node.basis.size()) +
             long(sizeof(int)) * long(node.members.size());
  if (graph_) bytes += graph_->MemoryBytes();
  return bytes;
}

// The k nearest of `members` (all samples if null) by Euclidean distance,
// merged into `best` (its `candidates` counts the samples compared).
void Classifier::Nearest(const VectorXf& f, const std::vector<int>* members, long exclude,
                         Prediction* best) const {
  const float f2 = f.squaredNorm();
  const int k = options_.neighbours;
  std::vector<std::pair<float, int>> found;
  auto consider = [&](int i, float d2) {
    if (i == exclude) return;
    if (int(found.size()) < k) {
      found.emplace_back(d2, i);
      std::push_heap(found.begin(), found.end());
    } else if (d2 < found.front().first) {
      std::pop_heap(found.begin(), found.end());
      found.back() = {d2, i};
      std::push_heap(found.begin(), found.end());
    }
  };
  if (members == nullptr) {
    const VectorXf dots = samples_ * f;
    for (long i = 0; i < samples_.rows(); ++i)
      consider(int(i), norms2_(i) + f2 - 2 * dots(i));
    best->candidates += samples_.rows();
  } else {
    for (int i : *members) consider(i, norms2_(i) + f2 - 2 * samples_.row(i).dot(f));
    best->candidates += long(members->size());
  }
  std::sort(found.begin(), found.end());
  if (found.empty()) return;
  // The expanded form ranks well but loses digits to cancellation: the
  // reported distances are computed directly.
  for (auto& [d2, i] : found) d2 = (samples_.row(i).transpose() - f).squaredNorm();
  best->sample = found.front().second;
  best->distance = std::sqrt(std::max(0.0f, found.front().first));
  best->label = labels_[best->sample];
  if (k > 1) {
    // Vote, weighted by rank so that ties go to the nearer; the reported
    // sample is the nearest of the winning label.
    std::map<int, double> votes;
    for (size_t r = 0; r < found.size(); ++r)
      votes[labels_[found[r].second]] += 1.0 + 1e-3 * (k - double(r));
    best->label = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
                    return a.second < b.second;
                  })->first;
    for (const auto& [d2, i] : found)
      if (labels_[i] == best->label) {
        best->sample = i;
        best->distance = std::sqrt(std::max(0.0f, d2));
        break;
      }
  }
}

Prediction Classifier::Predict(const float* feature, long exclude) const {
  SLEIGHT_ASSERT(!labels_.empty(), "Predict on an untrained classifier");
  VectorXf f = Eigen::Map<const VectorXf>(feature, dimension_);
  if (projection_.size() > 0) f = projection_.transpose() * (f - projection_mean_);
  return Search(f, exclude);
}

std::vector<Prediction> Classifier::NearestOfEachLabel(const float* feature,
                                                       int labels) const {
  SLEIGHT_ASSERT(!labels_.empty(), "Predict on an untrained classifier");
  VectorXf f = Eigen::Map<const VectorXf>(feature, dimension_);
  if (projection_.size() > 0) f = projection_.transpose() * (f - projection_mean_);
  const float f2 = f.squaredNorm();
  const VectorXf dots = samples_ * f;
  std::vector<float> best(static_cast<size_t>(labels),
                          std::numeric_limits<float>::infinity());
  std::vector<Prediction> out(static_cast<size_t>(labels));
  for (long i = 0; i < samples_.rows(); ++i) {
    const int label = labels_[size_t(i)];
    const float d2 = norms2_(i) + f2 - 2 * dots(i);
    if (label < 0 || label >= labels || d2 >= best[size_t(label)]) continue;
    best[size_t(label)] = d2;
    out[size_t(label)].sample = i;
  }
  for (int label = 0; label < labels; ++label) {
    Prediction& p = out[size_t(label)];
    p.label = label;
    p.candidates = samples_.rows();
    // As Nearest: the reported distance computed directly.
    if (p.sample >= 0) p.distance = (samples_.row(p.sample).transpose() - f).norm();
  }
  return out;
}

Prediction Classifier::PredictProjected(const float* projected, long exclude) const {
  SLEIGHT_ASSERT(!labels_.empty(), "Predict on an untrained classifier");
  return Search(Eigen::Map<const VectorXf>(projected, samples_.cols()), exclude);
}

Prediction Classifier::Search(const VectorXf& f, long exclude) const {
  Prediction best;
  if (graph_) {
    // The graph's nearest (one more when one is left out), ranked and voted
    // on exactly as the exact search does.
    long compared = 0;
    const std::vector<int> found =
        graph_->Search(f.data(), options_.neighbours + (exclude >= 0 ? 1 : 0), &compared);
    Nearest(f, &found, exclude, &best);
    best.candidates = compared;
    return best;
  }
  if (nodes_.empty()) {
    Nearest(f, nullptr, exclude, &best);
    return best;
  }
  // Best-first descent by residual: with one leaf, the paper's greedy
  // descent; with more, the next most promising branches as well.
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> frontier;
  frontier.push({Residual(nodes_[0], f), 0});
  std::vector<int> candidates;
  int leaves = 0;
  while (!frontier.empty() && leaves < options_.search_leaves) {
    const auto [residual, index] = frontier.top();
    frontier.pop();
    const Node& node = nodes_[index];
    if (node.leaf()) {
      if (leaves == 0) best.residual = residual, best.leaf = index;
      candidates.insert(candidates.end(), node.members.begin(), node.members.end());
      ++leaves;
      continue;
    }
    frontier.push({Residual(nodes_[node.left], f), node.left});
    frontier.push({Residual(nodes_[node.right], f), node.right});
  }
  if (leaves > 1) {
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  }
  const double residual = best.residual;
  const int leaf = best.leaf;
  Nearest(f, &candidates, exclude, &best);
  best.residual = residual;
  best.leaf = leaf;
  return best;
}

Prediction Classifier::Predict(const std::vector<float>& feature) const {
  SLEIGHT_ASSERT(int(feature.size()) == dimension_,
                 "feature of the classifier's dimension");
  return Predict(feature.data());
}

// Layout: options as text, then the dimension, labels, projection, samples
// and nodes; the model file around it holds the magic, version and CRC.
void Classifier::Write(std::ostream& out) const {
  std::ostringstream o;
  o << ClassifierMethodName(options_.method) << ' ' << options_.project_dims << ' '
    << options_.subspace_dims << ' ' << options_.residual_threshold << ' '
    << options_.soft_threshold << ' ' << options_.centre_subspaces << ' '
    << options_.search_leaves << ' ' << options_.neighbours << ' '
    << options_.em_iterations << ' ' << options_.min_leaf << ' ' << options_.max_depth
    << ' ' << options_.fit_samples << ' ' << options_.seed << ' ' << options_.hnsw_links
    << ' ' << options_.hnsw_build_candidates << ' ' << options_.hnsw_search_candidates;
  const std::string text = o.str();
  PutBinary<uint32_t>(out, uint32_t(text.size()));
  out.write(text.data(), std::streamsize(text.size()));
  PutBinary<int32_t>(out, dimension_);
  PutBinary<int64_t>(out, int64_t(labels_.size()));
  out.write(reinterpret_cast<const char*>(labels_.data()),
            std::streamsize(labels_.size() * sizeof(int)));
  PutFloats(out, projection_mean_.data(), projection_mean_.size());
  PutBinary<int32_t>(out, int32_t(projection_.cols()));
  PutFloats(out, projection_.data(), projection_.size());
  PutBinary<int32_t>(out, int32_t(samples_.cols()));
  PutFloats(out, samples_.data(), samples_.size());
  PutBinary<int32_t>(out, int32_t(nodes_.size()));
  for (const Node& node : nodes_) {
    PutBinary<int32_t>(out, node.left);
    PutBinary<int32_t>(out, node.right);
    PutFloats(out, node.mean.data(), node.mean.size());
    PutBinary<int32_t>(out, int32_t(node.basis.cols()));
    PutFloats(out, node.basis.data(), node.basis.size());
    PutBinary<int64_t>(out, int64_t(node.members.size()));
    out.write(reinterpret_cast<const char*>(node.members.data()),
              std::streamsize(node.members.size() * sizeof(int)));
  }
  const ClassifierSummary& s = summary_;
  PutBinary(out, s.depth);
  PutBinary(out, s.leaves);
  PutBinary(out, s.leaf_members);
  // The training time is the summary's, not the model's: 0 on disk, so that
  // the same inputs give the same bytes (#18 item 10).
  PutBinary(out, 0.0);
  // Version 2: the HNSW graph, if any.
  PutBinary<int32_t>(out, graph_ ? 1 : 0);
  if (graph_) graph_->Write(out);
}

namespace {
FileError CorruptClassifier(const std::string& source, const std::string& what) {
  return FileError(source, "corrupt classifier (" + what + ")");
}
}  // namespace

// The options, written as text; checked as a user's would be.
ClassifierOptions Classifier::ReadOptions(std::istream& in, const std::string& source,
                                          uint32_t version) {
  const uint32_t text_size = GetClassifierValue<uint32_t>(in, source);
  if (text_size > 4096) throw CorruptClassifier(source, "options");
  std::string text(text_size, '\0');
  if (!in.read(text.data(), text_size)) throw FileError(source, "truncated classifier");
  std::istringstream o(text);
  ClassifierOptions op;
  std::string method;
  o >> method >> op.project_dims >> op.subspace_dims >> op.residual_threshold >>
      op.soft_threshold >> op.centre_subspaces >> op.search_leaves >> op.neighbours >>
      op.em_iterations >> op.min_leaf >> op.max_depth >> op.fit_samples >> op.seed;
  if (version >= 2)
    o >> op.hnsw_links >> op.hnsw_build_candidates >> op.hnsw_search_candidates;
  try {
    if (o) op.method = ParseClassifierMethod(method);
  } catch (const OptionError& e) {
    throw CorruptClassifier(source, e.what());
  }
  if (!o || (version < 2 && op.method == ClassifierMethod::kHnsw))
    throw CorruptClassifier(source, "options");
  try {
    op.Check();
  } catch (const OptionError& e) {
    throw CorruptClassifier(source, e.what());
  }
  return op;
}

// The dimension, labels, global projection and samples; every count
// checked against the bytes left before it is allocated.
void Classifier::ReadSamples(std::istream& in, const std::string& source) {
  const long kLimit = 1L << 36;
  dimension_ = GetClassifierValue<int32_t>(in, source);
  const int64_t n = GetClassifierValue<int64_t>(in, source);
  if (dimension_ <= 0 || dimension_ > 1 << 20 || n <= 0 || n > kLimit ||
      n > Remaining(in) / 4)
    throw CorruptClassifier(source, "sizes");
  labels_.resize(n);
  if (!in.read(reinterpret_cast<char*>(labels_.data()), std::streamsize(n * sizeof(int))))
    throw FileError(source, "truncated classifier");
  for (int label : labels_)
    if (label < 0) throw CorruptClassifier(source, "a negative label");
  std::vector<float> mean = GetFloats(in, source, dimension_);
  const int pcols = GetClassifierValue<int32_t>(in, source);
  std::vector<float> proj = GetFloats(in, source, kLimit);
  if (pcols < 0 || (!mean.empty() && pcols < 1) ||
      long(proj.size()) != long(pcols) * (mean.empty() ? 0 : dimension_) ||
      (!mean.empty() && long(mean.size()) != dimension_))
    throw CorruptClassifier(source, "projection");
  projection_mean_ = Eigen::Map<VectorXf>(mean.data(), long(mean.size()));
  projection_ = Eigen::Map<MatrixXf>(proj.data(), mean.empty() ? 0 : dimension_, pcols);
  const int cols = GetClassifierValue<int32_t>(in, source);
  std::vector<float> samples = GetFloats(in, source, kLimit);
  if (cols < 1 || cols != (mean.empty() ? dimension_ : pcols) ||
      long(samples.size()) != n * cols)
    throw CorruptClassifier(source, "samples");
  samples_ = Eigen::Map<FeatureMatrix>(samples.data(), n, cols);
  norms2_ = samples_.rowwise().squaredNorm();
}

// Node `index` of `nodes`: its links (children after their parent, so that
// the descent cannot loop), subspace and members.
Classifier::Node Classifier::ReadNode(std::istream& in, const std::string& source,
                                      int index, int nodes) const {
  const int cols = int(samples_.cols());
  const long n = long(samples_.rows());
  Node node;
  node.left = GetClassifierValue<int32_t>(in, source);
  node.right = GetClassifierValue<int32_t>(in, source);
  if ((node.left >= 0) != (node.right >= 0) ||
      (node.left >= 0 && (node.left <= index || node.left >= nodes)) ||
      (node.right >= 0 && (node.right <= index || node.right >= nodes)))
    throw CorruptClassifier(source, "node links");
  std::vector<float> m = GetFloats(in, source, cols);
  if (!m.empty() && long(m.size()) != cols) throw CorruptClassifier(source, "node mean");
  node.mean = Eigen::Map<VectorXf>(m.data(), long(m.size()));
  const int bcols = GetClassifierValue<int32_t>(in, source);
  std::vector<float> basis = GetFloats(in, source, long(cols) * 512);
  if (bcols < 0 || long(basis.size()) != long(bcols) * cols)
    throw CorruptClassifier(source, "node basis");
  node.basis = Eigen::Map<MatrixXf>(basis.data(), cols, bcols);
  const int64_t count = GetClassifierValue<int64_t>(in, source);
  if (count < 0 || count > n || count > Remaining(in) / 4)
    throw CorruptClassifier(source, "leaf size");
  node.members.resize(count);
  if (!in.read(reinterpret_cast<char*>(node.members.data()),
               std::streamsize(count * sizeof(int))))
    throw FileError(source, "truncated classifier");
  for (int member : node.members)
    if (member < 0 || member >= n) throw CorruptClassifier(source, "leaf member");
  if (node.leaf() && node.members.empty())
    throw CorruptClassifier(source, "an empty leaf");
  return node;
}

Classifier Classifier::Read(std::istream& in, const std::string& source,
                            uint32_t version) {
  Classifier c;
  c.options_ = ReadOptions(in, source, version);
  const ClassifierOptions& op = c.options_;
  c.ReadSamples(in, source);
  const int nodes = GetClassifierValue<int32_t>(in, source);
  // A node takes at least 36 bytes (links, three counts).
  if (nodes < 0 || nodes > Remaining(in) / 36)
    throw CorruptClassifier(source, "node count");
  c.nodes_.reserve(nodes);
  for (int i = 0; i < nodes; ++i) c.nodes_.push_back(c.ReadNode(in, source, i, nodes));
  if (op.method == ClassifierMethod::kTree && nodes == 0)
    throw CorruptClassifier(source, "no tree");
  c.summary_.depth = GetClassifierValue<int>(in, source);
  c.summary_.leaves = GetClassifierValue<int>(in, source);
  c.summary_.leaf_members = GetClassifierValue<long>(in, source);
  c.summary_.seconds = GetClassifierValue<double>(in, source);
  if (version >= 2) {
    const int32_t has_graph = GetClassifierValue<int32_t>(in, source);
    if (has_graph != (op.method == ClassifierMethod::kHnsw ? 1 : 0))
      throw CorruptClassifier(source, "graph");
    if (has_graph) c.graph_ = Graph::Read(in, source, c.samples_, op);
  }
  c.summary_.samples = long(c.samples_.rows());
  c.summary_.dimension = c.dimension_;
  c.summary_.projected_dimension = int(c.samples_.cols());
  c.summary_.nodes = nodes;
  return c;
}

}  // namespace sleight
