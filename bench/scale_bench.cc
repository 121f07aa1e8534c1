#include "bench/scale_bench.h"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utility.hpp>

#include "bench/bench_support.h"
#include "fit/user_profile.h"
#include "models/rig_loader.h"
#include "synth/database.h"
#include "synth/generator.h"
#include "track/hand_regions.h"
#include "track/model.h"
#include "util/error.h"

namespace sleight {
namespace fs = std::filesystem;
namespace {

using bench::ScratchDir;
using bench::SecondsSince;
using Clock = bench::Clock;

// A database of about `samples` samples (24 letters x 15 views x per view).
double RenderDatabase(const HandRig& rig, long samples, uint64_t seed,
                      const std::string& dir) {
  SynthOptions synth;
  synth.per_view = int(std::max(1L, (samples + 359) / 360));
  synth.seed = seed;
  synth.builtin_forms = false;  // held-out renders of the library's letters, as before
  const auto start = Clock::now();
  GenerateDatabase(rig, SyntheticProfile(Side::kRight, 1), PoseLibrary::Builtin(), synth,
                   dir);
  return SecondsSince(start);
}

FeatureMatrix RowsOf(const std::vector<std::vector<float>>& f) {
  FeatureMatrix m(long(f.size()), long(f[0].size()));
  for (size_t i = 0; i < f.size(); ++i)
    std::memcpy(m.row(long(i)).data(), f[i].data(), sizeof(float) * m.cols());
  return m;
}

struct IndexConfig {
  std::string key, name;
  ClassifierOptions options;
};

std::vector<IndexConfig> IndexConfigs(const std::vector<std::string>& methods) {
  ClassifierOptions exact;  // the default: exact nearest neighbour after PCA 128
  ClassifierOptions tree = ClassifierOptions::Paper();
  tree.project_dims = exact.project_dims;
  ClassifierOptions centred = tree;
  centred.centre_subspaces = true;
  centred.search_leaves = 4;
  ClassifierOptions hnsw;
  hnsw.method = ClassifierMethod::kHnsw;
  const std::vector<IndexConfig> all{{"exact", "exact (default)", exact},
                                     {"tree", "tree (paper: 16-D, residual 0.1)", tree},
                                     {"tree-centred", "tree, centred, 4 leaves", centred},
                                     {"hnsw", "hnsw", hnsw}};
  std::vector<IndexConfig> chosen;
  for (const std::string& m : methods)
    for (const IndexConfig& c : all)
      if (c.key == m) chosen.push_back(c);
  return chosen;
}

}  // namespace

void ResetPeakMemory() {
  std::ofstream clear("/proc/self/clear_refs");
  if (clear) clear << "5";
}

long PeakMemoryBytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6)) * 1024;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return long(usage.ru_maxrss) * 1024;
}

void TrainBenchOptions::Check() const {
  if (database.empty() && (samples < 360 || samples > 2000000))
    throw OptionError("--samples: must be 360..2000000");
  if (!database.empty() && !fs::is_directory(database))
    throw FileError(database, "no such database folder");
  classifier.Check();
  nets.Check();
  if (threads < 0 || threads > 256) throw OptionError("--threads: must be 0..256");
}

namespace {

// Milliseconds of the networks' answer for one silhouette at a time, as the
// tracker asks, over the first 200 samples of the database.
double NetQueryMs(const TrackModel& model, const std::string& db) {
  std::vector<std::vector<uint8_t>> silhouettes;
  const DatabaseReader reader(db);
  for (const Sample& s : reader.ReadChunk(0)) {
    const HandRegion region = RegionFromMask(s.grey, s.mask);
    if (region.area_px > 0) silhouettes.push_back(CanonicalSilhouette(region.mask));
    if (silhouettes.size() == 200) break;
  }
  if (silhouettes.empty()) return 0;
  const auto start = Clock::now();
  for (const std::vector<uint8_t>& s : silhouettes) model.nets.LogProbabilities({s});
  return 1000 * SecondsSince(start) / double(silhouettes.size());
}

}  // namespace

TrainBenchResult RunTrainBench(const TrainBenchOptions& o,
                               const std::function<void(const std::string&)>& log) {
  o.Check();
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const ScratchDir scratch("scale");
  TrainBenchResult r;
  std::string db = o.database;
  if (db.empty()) {
    db = scratch / "db";
    if (log) log("rendering a database of " + std::to_string(o.samples) + " samples");
    r.synth_s = RenderDatabase(rig, o.samples, 1, db);
  }
  TrainOptions train;
  train.stream_above =
      0;  // streamed at every size, as train streams above 100,000 samples
  train.classifier = o.classifier;
  train.nets = o.nets;
  if (o.nets.networks > 0) train.stream_above = TrainOptions{}.stream_above;
  train.threads = o.threads;
  if (log) log("training on " + db);
  ResetPeakMemory();
  auto start = Clock::now();
  const TrackModel model = TrainFromDatabase(rig, db, train);
  r.train_s = SecondsSince(start);
  start = Clock::now();
  model.Write(scratch / "model.bin");
  r.write_s = SecondsSince(start);
  r.peak_rss_bytes = PeakMemoryBytes();
  r.samples = model.classifier.size();
  r.model_bytes = long(fs::file_size(scratch / "model.bin"));
  r.index_bytes = model.classifier.MemoryBytes();
  r.summary = model.classifier.summary().ToString();
  if (!model.nets.empty()) {
    r.nets_s = model.nets.summary().seconds;
    r.summary += "; " + model.nets.summary().ToString();
    r.net_query_ms = NetQueryMs(model, db);
  }
  return r;
}

void IndexBenchOptions::Check() const {
  if (database.empty()) {
    if (sizes.empty()) throw OptionError("--sizes: at least one size");
    for (long s : sizes)
      if (s < 360 || s > 2000000) throw OptionError("--sizes: each must be 360..2000000");
  } else if (!fs::is_directory(database)) {
    throw FileError(database, "no such database folder");
  }
  if (test_samples < 360 || test_samples > 1000000)
    throw OptionError("--test-samples: must be 360..1000000");
  if (search_candidates.empty()) throw OptionError("--search-candidates: at least one");
  for (int c : search_candidates)
    if (c < 1 || c > 4096) throw OptionError("--search-candidates: each must be 1..4096");
  if (methods.empty() || methods[0] != "exact")
    throw OptionError(
        "--methods: must start with exact (the others are compared with it)");
  for (const std::string& m : methods)
    if (m != "exact" && m != "tree" && m != "tree-centred" && m != "hnsw")
      throw OptionError("--methods: expected exact, tree, tree-centred or hnsw, got '" +
                        m + "'");
}

namespace {

// The training set as the index sees it: features projected (by the
// builder's projection, or one fitted to all of them), and their labels.
struct ProjectedSet {
  FeatureMatrix x;
  int raw_dim = 0;
  FeatureProjection projection;
  std::vector<int> labels;
};

ProjectedSet ProjectedTrainingSet(const ModelBuilder& builder) {
  ProjectedSet set;
  set.x = RowsOf(builder.features());
  set.raw_dim =
      builder.projected() ? int(builder.projection().mean.size()) : int(set.x.cols());
  set.projection = builder.projection();
  if (!builder.projected()) {
    // A database no larger than the PCA's sample does not stream: all of it is the
    // sample.
    set.projection = Classifier::FitProjection(set.x, ClassifierOptions{});
    if (!set.projection.empty())
      set.x = (set.x.rowwise() - set.projection.mean.transpose()) * set.projection.basis;
  }
  for (const SampleRecord& r : builder.records()) set.labels.push_back(r.label);
  return set;
}

// The training's own path: the database's features streamed, projected as
// they are read (as train does with a database of more than 100,000 samples).
void StreamFeatures(const HandRig& rig, const std::string& db, ModelBuilder* builder,
                    const std::function<void(const std::string&)>& log) {
  if (log) log("features of " + db);
  const auto features_start = Clock::now();
  AddDatabase(rig, db, builder);
  if (log) {
    char line[160];
    std::snprintf(
        line, sizeof line,
        "  %ld samples' features streamed in %.0f s; peak memory so far %.0f MB",
        builder->size(), SecondsSince(features_start), PeakMemoryBytes() / 1e6);
    log(line);
  }
}

// The held-out samples queried on one index: accuracy (of the letter, and of
// the view within one), queries a second, candidates, and how often the
// neighbour is as near as the exact one's (`exact_distance`, set by the
// first index queried; ties count: samples of equal features are equally
// right).
void QueryHeldOut(const Classifier& c, const ModelBuilder& test,
                  const ModelBuilder& builder, std::vector<double>* exact_distance,
                  IndexRow* row) {
  long right = 0, right_view = 0, same = 0;
  double candidates = 0;
  const auto& features = test.features();
  std::vector<double> distance(features.size());
  const auto start = Clock::now();
  for (size_t i = 0; i < features.size(); ++i) {
    const Prediction p = c.Predict(features[i]);
    distance[i] = p.distance;
    const SampleRecord& truth = test.records()[i];
    right += p.label == truth.label;
    right_view += p.label == truth.label &&
                  std::abs(builder.records()[p.sample].view - truth.view) <= 1;
    candidates += double(p.candidates);
  }
  row->queries_per_s = features.size() / SecondsSince(start);
  if (exact_distance->empty()) *exact_distance = distance;
  for (size_t i = 0; i < distance.size(); ++i)
    same += distance[i] <= (*exact_distance)[i] * (1 + 1e-5) + 1e-9;
  row->accuracy = double(right) / features.size();
  row->view_accuracy = double(right_view) / features.size();
  row->same_as_exact = double(same) / features.size();
  row->candidates = candidates / features.size();
}

void LogIndexRow(const IndexRow& row,
                 const std::function<void(const std::string&)>& log) {
  if (!log) return;
  char line[256];
  std::snprintf(line, sizeof line,
                "  %-40s acc %.3f view %.3f same %.3f %8.0f q/s %8.0f cand build "
                "%.1f s %.0f MB",
                row.name.c_str(), row.accuracy, row.view_accuracy, row.same_as_exact,
                row.queries_per_s, row.candidates, row.build_s, row.memory_bytes / 1e6);
  log(line);
}

// Every index of the options built on the set and queried with the
// held-out samples; HNSW once per number of search candidates.
void BenchIndexes(const IndexBenchOptions& o, const ProjectedSet& set,
                  const ModelBuilder& test, const ModelBuilder& builder,
                  const std::function<void(const std::string&)>& log,
                  IndexBenchResult* result) {
  std::vector<double> exact_distance;
  for (const IndexConfig& config : IndexConfigs(o.methods)) {
    const auto start = Clock::now();
    Classifier c = Classifier::TrainProjected(set.raw_dim, set.projection, set.x,
                                              set.labels, config.options);
    const double build_s = SecondsSince(start);
    const bool hnsw = config.options.method == ClassifierMethod::kHnsw;
    for (size_t e = 0; e < (hnsw ? o.search_candidates.size() : 1); ++e) {
      IndexRow row;
      row.name = config.name;
      if (hnsw) {
        c.SetSearchCandidates(o.search_candidates[e]);
        row.name += ", " + std::to_string(o.search_candidates[e]) + " candidates";
      }
      row.database = set.x.rows();
      row.build_s = build_s;
      row.memory_bytes = c.MemoryBytes();
      QueryHeldOut(c, test, builder, &exact_distance, &row);
      result->rows.push_back(row);
      LogIndexRow(row, log);
    }
  }
}

}  // namespace

IndexBenchResult RunIndexBench(const IndexBenchOptions& o,
                               const std::function<void(const std::string&)>& log) {
  o.Check();
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const ScratchDir scratch("scale");
  // One core: OpenCV's own threads would otherwise share the queries' work.
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  struct RestoreThreads {
    int n;
    ~RestoreThreads() { cv::setNumThreads(n); }
  } restore{cv_threads};
  if (log) log("held-out samples: " + std::to_string(o.test_samples) + " (seed 2)");
  TrainOptions raw;
  raw.stream_above = LONG_MAX;
  ModelBuilder test(raw);
  RenderDatabase(rig, o.test_samples, 2, scratch / "test-db");
  AddDatabase(rig, scratch / "test-db", &test);
  fs::remove_all(scratch / "test-db");
  const std::vector<long> sizes = o.database.empty() ? o.sizes : std::vector<long>{0};
  IndexBenchResult result;
  ResetPeakMemory();
  for (long size : sizes) {
    std::string db = o.database;
    if (db.empty()) {
      db = scratch / "train-db";
      if (log)
        log("rendering a database of " + std::to_string(size) + " samples (seed 1)");
      RenderDatabase(rig, size, 1, db);
    }
    TrainOptions streamed;
    streamed.stream_above = 0;
    ModelBuilder builder(streamed);
    StreamFeatures(rig, db, &builder, log);
    if (o.database.empty()) fs::remove_all(db);
    // The labels are the database's in both builders: the same manifest order.
    if (builder.labels() != test.labels())
      throw FileError(db, "not a database of the 24 letters (held-out labels)");
    BenchIndexes(o, ProjectedTrainingSet(builder), test, builder, log, &result);
  }
  result.peak_rss_bytes = PeakMemoryBytes();
  return result;
}

}  // namespace sleight
