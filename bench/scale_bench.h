// Training and queries at a million samples (issue #17): `sleight bench
// train` measures the time and peak memory of training a model on a
// database (the training streams: only projected features are held), and
// `sleight bench index` the three searches on the same projected features
// (exact nearest neighbour, the paper's VQPCA tree, HNSW) for held-out
// accuracy, queries a second on one core, build time and memory, at several
// database sizes.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "track/classifier.h"

namespace sleight {

struct TrainBenchOptions {
  long samples = 36000;  // rendered first (seed 1; rounded to letters x views) ...
  std::string database;  // ... unless an existing database folder is given
  ClassifierOptions classifier;
  SilhouetteNetOptions nets;  // with networks the database is held, not streamed
  int threads = 0;            // feature threads (0: one per core)
  void Check() const;
};

struct TrainBenchResult {
  long samples = 0;
  double synth_s = 0;  // rendering the database (0 with a given one)
  double train_s = 0;  // reading, features, projection, index, leave-one-out checks
  double write_s = 0;
  long peak_rss_bytes = 0;  // the process's peak while training and writing
  long model_bytes = 0;     // the model file
  long index_bytes = 0;     // Classifier::MemoryBytes
  std::string summary;      // ClassifierSummary::ToString
  double nets_s = 0;        // the networks' training, part of train_s
  double net_query_ms =
      0;  // the networks' log-probabilities of one silhouette, one at a time
};

TrainBenchResult RunTrainBench(
    const TrainBenchOptions& options,
    const std::function<void(const std::string&)>& log = nullptr);

struct IndexBenchOptions {
  std::vector<long> sizes{36000};  // training databases rendered with seed 1 ...
  std::string database;            // ... or one existing database instead
  long test_samples = 2400;        // held-out samples (seed 2)
  std::vector<int> search_candidates{16, 32, 64};  // HNSW candidate lists measured
  // In this order (exact first: the others are compared with it): exact,
  // tree (the paper's), tree-centred (4 leaves), hnsw.
  std::vector<std::string> methods{"exact", "tree", "tree-centred", "hnsw"};
  void Check() const;
};

struct IndexRow {
  std::string name;
  long database = 0;
  double accuracy = 0;       // the held-out samples' letters
  double view_accuracy = 0;  // right letter and view within one step
  double same_as_exact =
      0;  // a neighbour as near as exact search's (recall at 1, ties counted)
  double queries_per_s = 0;  // one thread
  double candidates = 0;     // distances computed a query, mean
  double build_s = 0;  // the index on projected features (the PCA and features excluded)
  long memory_bytes = 0;  // Classifier::MemoryBytes
};

struct IndexBenchResult {
  std::vector<IndexRow> rows;
  long peak_rss_bytes = 0;
};

IndexBenchResult RunIndexBench(
    const IndexBenchOptions& options,
    const std::function<void(const std::string&)>& log = nullptr);

// The process's peak resident memory since the last ResetPeakMemory (Linux:
// VmHWM, which writing 5 to /proc/self/clear_refs resets), else since it
// started (getrusage).
void ResetPeakMemory();
long PeakMemoryBytes();

}  // namespace sleight
