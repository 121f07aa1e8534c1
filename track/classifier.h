// The classifier (paper, section 5): a binary tree of linear subspaces built
// by recursive VQPCA with k = 2 (EM on the normalised projection residual),
// split until every member's residual is below a threshold, optionally
// softened (a sample near both subspaces goes to both children); a query
// descends by the better residual and is classified by nearest neighbour at
// the leaf. Exact nearest neighbour over all samples is the other method.
//
// Beyond the paper, and measured in `sleight bench track` (its classifier
// table, README "Speed"): subspaces may
// be centred on their members' mean, the search may visit several leaves
// (best first by residual), and a global PCA may first project every feature
// to fewer dimensions (which makes both methods faster and, on real photos,
// more accurate).
//
// Beyond the paper, for databases of a million samples (issue #17): an
// approximate nearest-neighbour index, HNSW (Malkov and Yashunin 2018, by
// hnswlib), over the projected features; its graph is stored in the model
// in our own format and checked in full before hnswlib sees it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace sleight {

using FeatureMatrix =
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The defaults are the best configuration measured (README, "Letters on real
// photos"): exact nearest neighbour after a 128-D PCA. The tree's own
// parameters default to the paper's values; Paper() selects its method.
// How a query finds its nearest training sample: the paper's VQPCA tree,
// exact nearest neighbour, or HNSW (approximate, for large databases).
enum class ClassifierMethod { kTree, kNearest, kHnsw };
// "tree", "nearest" or "hnsw" (as on the command line and in model files);
// OptionError naming `method` and the choices otherwise.
ClassifierMethod ParseClassifierMethod(const std::string& name);
const char* ClassifierMethodName(ClassifierMethod method);

struct ClassifierOptions {
  ClassifierMethod method = ClassifierMethod::kNearest;
  int project_dims = 128;           // global PCA first, to this many dimensions (0: none)
  int subspace_dims = 16;           // the paper's 16-dimensional PCAs
  double residual_threshold = 0.1;  // stop splitting when every member is below this
  double soft_threshold = 0;      // > 0: a sample below it for both children goes to both
  bool centre_subspaces = false;  // the paper's subspaces pass through the origin
  int search_leaves = 1;          // leaves visited per query (1: the paper's descent)
  int neighbours = 1;             // k of the k-nearest-neighbour vote (1: nearest)
  int em_iterations = 12;
  int min_leaf = 24;  // a group smaller than this is not split
  int max_depth = 24;
  int fit_samples = 3000;  // members a node's PCA and EM are fitted on, at most
  // "hnsw": links per node (2x on the bottom layer), the candidate list's
  // length while building and while searching (more: slower, more exact).
  int hnsw_links = 16;
  int hnsw_build_candidates = 100;
  int hnsw_search_candidates = 64;
  uint64_t seed = 1;
  void Check() const;                // OptionError naming the option
  static ClassifierOptions Paper();  // the VQPCA tree on the full features
};

struct Prediction {
  long sample = -1;     // index of the nearest training sample
  int label = -1;       // its label (or the k-NN vote's)
  double distance = 0;  // Euclidean, in the (projected) feature space
  double residual = 0;  // normalised projection residual at the leaf (0 for "nearest")
  int leaf = -1;        // node index of the best leaf (-1 for "nearest")
  long candidates = 0;  // samples compared
};

struct ClassifierSummary {
  long samples = 0;
  int dimension = 0, projected_dimension = 0;
  int nodes = 0, leaves = 0, depth = 0;
  long leaf_members = 0;  // summed: above `samples` when softened
  double seconds = 0;     // the training's; 0 for a classifier read from a file
  std::string ToString() const;
};

// The global PCA (ClassifierOptions::project_dims): a feature f of D values
// becomes basis^T (f - mean). Empty: none (the features are used as they are).
struct FeatureProjection {
  Eigen::VectorXf mean;   // D
  Eigen::MatrixXf basis;  // D x project_dims, orthonormal columns
  bool empty() const { return basis.size() == 0; }
  std::vector<float> Apply(
      const float* feature) const;  // mean.size() values in, basis.cols() out
};

class Classifier {
 public:
  Classifier() = default;
  // `features` is N x D, `labels` N values in [0, number of labels).
  static Classifier Train(const FeatureMatrix& features, const std::vector<int>& labels,
                          const ClassifierOptions& options);

  // Training that streams (issue #17): the projection fitted on a sample of
  // the features (at most ProjectionSamples(options) rows, evenly spread),
  // then a classifier on features already projected with it, so that the
  // raw features of a large database are never held at once. Train is
  // FitProjection on its evenly spread rows, then TrainProjected.
  static long ProjectionSamples(const ClassifierOptions& options);
  static FeatureProjection FitProjection(const FeatureMatrix& sample,
                                         const ClassifierOptions& options);
  static Classifier TrainProjected(int dimension, FeatureProjection projection,
                                   FeatureMatrix projected,
                                   const std::vector<int>& labels,
                                   const ClassifierOptions& options);

  // `dimension()` values; `exclude` a training sample to leave out (the
  // leave-one-out checks of the database).
  Prediction Predict(const float* feature, long exclude = -1) const;
  Prediction Predict(const std::vector<float>& feature) const;
  // A feature already projected (`projected_dimension()` values).
  Prediction PredictProjected(const float* projected, long exclude = -1) const;
  // Training sample i's own (projected) feature, leaving it out.
  Prediction PredictSample(long i) const {
    return PredictProjected(samples_.row(i).data(), i);
  }

  // Every label's nearest training sample by exact search over all samples,
  // whatever the method (the silhouette networks' combined score, model.h):
  // `labels` predictions, one per label, with sample -1 for a label that no
  // sample has. `dimension()` values.
  std::vector<Prediction> NearestOfEachLabel(const float* feature, int labels) const;

  int projected_dimension() const { return int(samples_.cols()); }
  // "hnsw": the search's candidate list, changed without rebuilding the
  // graph (copies share the graph, and so this setting); not while another
  // thread queries.
  void SetSearchCandidates(int candidates);
  // Bytes held for queries: samples, projection, tree or graph.
  long MemoryBytes() const;

  int dimension() const { return dimension_; }
  long size() const { return long(labels_.size()); }
  const ClassifierOptions& options() const { return options_; }
  const ClassifierSummary& summary() const { return summary_; }
  const std::vector<int>& labels() const { return labels_; }

  // Binary (de)serialisation of everything above, for the model file.
  void Write(std::ostream& out) const;
  // FileError naming `source` if the bytes are short or inconsistent.
  // `version` is the model file's: version 1 has no HNSW options or graph.
  static Classifier Read(std::istream& in, const std::string& source,
                         uint32_t version = 2);

 private:
  struct Node {
    Eigen::VectorXf mean;   // empty: the subspace passes through the origin
    Eigen::MatrixXf basis;  // columns: an orthonormal basis of the subspace
    int left = -1, right = -1;
    std::vector<int> members;  // a leaf's samples
    bool leaf() const { return left < 0; }
  };
  double Residual(const Node& node, const Eigen::VectorXf& f) const;
  int Build(const std::vector<int>& members, int depth);
  void Split(const std::vector<int>& members, std::vector<int>* a,
             std::vector<int>* b) const;
  Node FitNode(const std::vector<int>& members) const;
  void Nearest(const Eigen::VectorXf& f, const std::vector<int>* members, long exclude,
               Prediction* best) const;
  Prediction Search(const Eigen::VectorXf& f, long exclude) const;
  // Read's parts, in the file's order.
  static ClassifierOptions ReadOptions(std::istream& in, const std::string& source,
                                       uint32_t version);
  void ReadSamples(std::istream& in, const std::string& source);
  Node ReadNode(std::istream& in, const std::string& source, int index, int nodes) const;
  class Graph;  // the HNSW index (classifier.cc)

  ClassifierOptions options_;
  ClassifierSummary summary_;
  int dimension_ = 0;
  Eigen::VectorXf projection_mean_;  // global PCA (empty: none)
  Eigen::MatrixXf projection_;       // D x project_dims
  FeatureMatrix samples_;            // N x (projected) dimension
  Eigen::VectorXf norms2_;           // squared norm of each sample
  std::vector<int> labels_;
  std::vector<Node> nodes_;       // nodes_[0] is the root
  std::shared_ptr<Graph> graph_;  // "hnsw" only; read-only once built, shared by copies
};

}  // namespace sleight
