// sleight bench: speed measurements (never timed assertions in tests).
#include <cstdio>
#include <cstring>

#include "cli/commands.h"
#include "cli/common.h"
#include "util/error.h"
#include "util/json_file.h"

#ifdef SLEIGHT_HAVE_BENCH
#include "bench/fit_bench.h"
#include "bench/render_bench.h"
#include "bench/scale_bench.h"
#include "bench/synth_bench.h"
#include "bench/track_bench.h"
#include "track/tracker.h"
#include "util/strings.h"
#endif

namespace sleight::cli {

#ifdef SLEIGHT_HAVE_BENCH
namespace {

// Every target's options; a target reads its own.
struct BenchArgs {
  std::string target;
  bool json = false;
  RenderBenchOptions render;
  TrackBenchOptions track;
  std::string sizes = "3600,36000";
  bool speed_only = false;
  FitBenchOptions fit;
  long samples = 8000;
  int size = 128;
  TrainBenchOptions train;
  IndexBenchOptions index;
  std::string database, search_candidates = "16,32,64";
  std::string method = ClassifierMethodName(TrainBenchOptions{}.classifier.method);
  std::string methods = "exact,tree,tree-centred,hnsw";
};

// The options of track, synth, train and index.
void AddTargetOptions(CLI::App& app, BenchArgs* a) {
  app.add_option("--sizes", a->sizes,
                 "track: training database sizes to compare the classifiers at")
      ->capture_default_str();
  app.add_option("--test-samples", a->track.test_samples, "track: held-out samples")
      ->capture_default_str();
  app.add_flag("--speed-only", a->speed_only, "track: only the frames a second");
  app.add_option("--real", a->track.real_video,
                 "track: also a real video, in the same run (the demo's fit and database "
                 "for it; decoding excluded)");
  app.add_option("--samples", a->samples,
                 "synth: samples to generate; train: the database's (default 36000)")
      ->capture_default_str();
  app.add_option("--database", a->database,
                 "train, index: an existing database folder instead of rendering one");
  app.add_option("--method", a->method, "train: the classifier (nearest, tree or hnsw)")
      ->capture_default_str();
  app.add_option("--networks", a->train.nets.networks,
                 "train: silhouette networks too (their training and query time)")
      ->capture_default_str();
  app.add_option("--net-threads", a->train.nets.threads,
                 "train: the networks' libtorch threads (0: one per core)")
      ->capture_default_str();
  app.add_option("--search-candidates", a->search_candidates,
                 "index: hnsw candidate lists to measure")
      ->capture_default_str();
  app.add_option("--methods", a->methods, "index: the searches to measure, exact first")
      ->capture_default_str();
}

// The target, the output's form and the options every target shares.
void AddBenchOptions(CLI::App& app, BenchArgs* a) {
  app.add_option("target", a->target,
                 "What to measure: render, fit, synth, track, train or index")
      ->required();
  AddTargetOptions(app, a);
  app.add_option("--size", a->size, "synth: image size")->capture_default_str();
  app.add_option("--photos", a->fit.photos, "fit: how many rendered photos")
      ->capture_default_str();
  app.add_flag("--json", a->json, "Print a JSON list of records");
  app.add_option("--seconds", a->render.seconds_per_case, "Measuring time per record")
      ->capture_default_str();
  app.add_option("--threads", a->render.max_threads,
                 "Most threads to measure (0: all cores)")
      ->capture_default_str();
  app.add_option("--seed", a->render.seed, "Seed of the random poses")
      ->capture_default_str()
      ->check(SeedCheck());
}

// A benchmark's progress lines, on standard error.
void PrintProgress(const std::string& line) {
  std::fprintf(stderr, "%s\n", line.c_str());
}

void PrintTrackJson(const TrackBenchResult& r, const std::string& real_video) {
  const TrackSpeed& s = r.speed;
  Json rows = Json::array();
  for (const ClassifierRow& c : r.classifiers)
    rows.push_back({{"name", c.name},
                    {"database", c.database},
                    {"accuracy", c.accuracy},
                    {"view_accuracy", c.view_accuracy},
                    {"queries_per_s", std::round(c.queries_per_s)},
                    {"candidates", std::round(c.candidates)},
                    {"leaves", c.leaves},
                    {"train_s", c.train_s}});
  Json real = nullptr;
  if (r.real.frames > 0)
    real = {{"video", real_video},
            {"frames", r.real.frames},
            {"width", r.real.width},
            {"height", r.real.height},
            {"observe_fps", std::round(r.real.observe_fps)},
            {"track_fps", std::round(r.real.track_fps)},
            {"track_fps_ratio", r.real.track_fps / s.track_fps},
            {"observe_fps_ratio", r.real.observe_fps / s.observe_fps}};
  std::printf("%s\n", Json{{"frames", s.frames},
                           {"width", s.width},
                           {"height", s.height},
                           {"observe_fps", std::round(s.observe_fps)},
                           {"track_fps", std::round(s.track_fps)},
                           {"real", real},
                           {"decode_observe_fps", std::round(s.decode_observe_fps)},
                           {"solve_ms_per_frame", s.solve_ms_per_frame},
                           {"accuracy", s.accuracy},
                           {"classifiers", rows}}
                          .dump(2)
                          .c_str());
}

void PrintTrackText(const TrackBenchResult& r, const std::string& real_video) {
  const TrackSpeed& s = r.speed;
  std::printf(
      "track %dx%d, one thread: %.0f frames/s decoding excluded, %.0f included; "
      "frame decisions and "
      "interpolation %.3f ms a frame; the rendered word %.3f right\n",
      s.width, s.height, s.observe_fps, s.decode_observe_fps, s.solve_ms_per_frame,
      s.accuracy);
  std::printf(
      "track's per-frame work (faces every %d frames, regions, features, matches), "
      "decoding excluded: "
      "rendered %dx%d %.0f frames/s (observing alone %.0f)",
      TrackerOptions{}.face_interval, s.width, s.height, s.track_fps, s.observe_fps);
  if (r.real.frames > 0)
    std::printf(
        "; %s %dx%d %.0f frames/s, %.2f of the rendered (observing alone %.0f, %.2f)",
        real_video.c_str(), r.real.width, r.real.height, r.real.track_fps,
        r.real.track_fps / s.track_fps, r.real.observe_fps,
        r.real.observe_fps / s.observe_fps);
  std::printf("\n");
  if (!r.classifiers.empty())
    std::printf("%-48s %8s %8s %6s %10s %10s %7s %8s\n", "classifier", "database",
                "accuracy", "view", "queries/s", "candidates", "leaves", "train s");
  for (const ClassifierRow& c : r.classifiers)
    std::printf("%-48s %8ld %8.3f %6.3f %10.0f %10.0f %7d %8.1f\n", c.name.c_str(),
                c.database, c.accuracy, c.view_accuracy, c.queries_per_s, c.candidates,
                c.leaves, c.train_s);
}

int BenchTrack(const CLI::App& app, BenchArgs& a) {
  a.track.sizes.clear();
  for (double v : ParseNumberList(a.sizes, "--sizes")) a.track.sizes.push_back(long(v));
  a.track.classifiers = !a.speed_only;
  if (app.count("--seconds")) a.track.seconds = a.render.seconds_per_case;
  const TrackBenchResult r = RunTrackBench(a.track, PrintProgress);
  if (a.json)
    PrintTrackJson(r, a.track.real_video);
  else
    PrintTrackText(r, a.track.real_video);
  return 0;
}

int BenchTrain(const CLI::App& app, BenchArgs& a) {
  if (app.count("--samples")) a.train.samples = a.samples;
  a.train.database = a.database;
  a.train.threads = a.render.max_threads;
  a.train.classifier.method = ParseClassifierMethod(a.method);
  const TrainBenchResult r = RunTrainBench(a.train, PrintProgress);
  if (a.json) {
    std::printf("%s\n", Json{{"samples", r.samples},
                             {"method", a.method},
                             {"synth_s", r.synth_s},
                             {"train_s", r.train_s},
                             {"write_s", r.write_s},
                             {"peak_rss_bytes", r.peak_rss_bytes},
                             {"model_bytes", r.model_bytes},
                             {"index_bytes", r.index_bytes},
                             {"networks", a.train.nets.networks},
                             {"net_threads", a.train.nets.threads},
                             {"networks_s", r.nets_s},
                             {"network_query_ms", r.net_query_ms}}
                            .dump(2)
                            .c_str());
  } else {
    std::printf(
        "train %s on %ld samples: %.1f s (writing %.1f s), peak memory %.0f MB, "
        "model file %.0f MB, "
        "index %.0f MB in memory; %s\n",
        a.method.c_str(), r.samples, r.train_s, r.write_s, r.peak_rss_bytes / 1e6,
        r.model_bytes / 1e6, r.index_bytes / 1e6, r.summary.c_str());
    if (a.train.nets.networks > 0)
      std::printf(
          "networks: %.1f s of the training, %.2f ms a silhouette (one at a time)\n",
          r.nets_s, r.net_query_ms);
  }
  return 0;
}

void PrintIndex(const IndexBenchResult& r, bool json) {
  Json rows = Json::array();
  for (const IndexRow& c : r.rows)
    rows.push_back({{"name", c.name},
                    {"database", c.database},
                    {"accuracy", c.accuracy},
                    {"view_accuracy", c.view_accuracy},
                    {"same_as_exact", c.same_as_exact},
                    {"queries_per_s", std::round(c.queries_per_s)},
                    {"candidates", std::round(c.candidates)},
                    {"build_s", c.build_s},
                    {"memory_bytes", c.memory_bytes}});
  if (json) {
    std::printf(
        "%s\n",
        Json{{"rows", rows}, {"peak_rss_bytes", r.peak_rss_bytes}}.dump(2).c_str());
    return;
  }
  std::printf("%-40s %8s %8s %6s %6s %10s %10s %8s %8s\n", "index (PCA 128, one thread)",
              "database", "accuracy", "view", "same", "queries/s", "distances", "build s",
              "MB");
  for (const IndexRow& c : r.rows)
    std::printf("%-40s %8ld %8.3f %6.3f %6.3f %10.0f %10.0f %8.1f %8.0f\n",
                c.name.c_str(), c.database, c.accuracy, c.view_accuracy, c.same_as_exact,
                c.queries_per_s, c.candidates, c.build_s, c.memory_bytes / 1e6);
  std::printf("peak memory %.0f MB\n", r.peak_rss_bytes / 1e6);
}

int BenchIndex(const CLI::App& app, BenchArgs& a) {
  if (app.count("--sizes")) {
    a.index.sizes.clear();
    for (double v : ParseNumberList(a.sizes, "--sizes")) a.index.sizes.push_back(long(v));
  }
  a.index.database = a.database;
  if (app.count("--test-samples")) a.index.test_samples = a.track.test_samples;
  a.index.methods = SplitString(a.methods, ',');
  a.index.search_candidates.clear();
  for (double v : ParseNumberList(a.search_candidates, "--search-candidates"))
    a.index.search_candidates.push_back(int(v));
  PrintIndex(RunIndexBench(a.index, PrintProgress), a.json);
  return 0;
}

int BenchSynth(const BenchArgs& a) {
  // Both paths in one run, so that their ratio is free of the machine's noise.
  const SynthBenchResult r = RunSynthBench(a.samples, a.size, a.render.max_threads);
  const SynthBenchResult s =
      RunSynthBench(a.samples, a.size, a.render.max_threads, /*segment=*/true);
  if (a.json) {
    std::printf("%s\n", Json{{"samples", r.samples},
                             {"size", r.size},
                             {"threads", r.threads},
                             {"seconds", r.seconds},
                             {"samples_per_s", std::round(r.samples_per_s)},
                             {"segmented_seconds", s.seconds},
                             {"segmented_samples_per_s", std::round(s.samples_per_s)}}
                            .dump(2)
                            .c_str());
  } else {
    std::printf(
        "%ld samples at %dx%d on %d threads in %.1f s: %.0f samples/s; with "
        "segmentation in the loop "
        "(--segment) %.1f s: %.0f samples/s\n",
        r.samples, r.size, r.size, r.threads, r.seconds, r.samples_per_s, s.seconds,
        s.samples_per_s);
  }
  return 0;
}

// The fit records' totals per path: [0] silhouettes on the CPU, [1] with OpenGL.
struct FitTotals {
  double total[2] = {0, 0}, worst[2] = {0, 0};
  int ok[2] = {0, 0}, count[2] = {0, 0};
  double Mean(int p) const { return total[p] / count[p]; }
};

void PrintFitTotals(const FitTotals& t, const Json& list, bool json) {
  if (json) {
    Json out = {{"photos", list},
                {"seconds_per_photo", t.Mean(0)},
                {"worst_seconds", t.worst[0]},
                {"ok", t.ok[0]}};
    if (t.count[1] > 0)
      out["opengl"] = {{"seconds_per_photo", t.Mean(1)},
                       {"worst_seconds", t.worst[1]},
                       {"ok", t.ok[1]},
                       {"speedup", t.Mean(1) / t.Mean(0)}};
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  for (int p = 0; p < 2; ++p)
    if (t.count[p] > 0)
      std::printf(
          "%s silhouettes: %d/%d within IoU >= 0.95, scale 5%%, fingers 8%%; %.2f "
          "s per photo "
          "(worst %.2f), one thread\n",
          p == 0 ? "cpu" : "opengl", t.ok[p], t.count[p], t.Mean(p), t.worst[p]);
  if (t.count[1] > 0)
    std::printf("cpu silhouettes fit %.2fx as fast as opengl's, in this run\n",
                t.Mean(1) / t.Mean(0));
}

int BenchFit(const BenchArgs& a) {
  const auto records = RunFitBench(a.fit);
  Json list = Json::array();
  FitTotals t;
  if (!a.json)
    std::printf("%-6s %-7s %8s %7s %8s %8s  %s\n", "seed", "path", "seconds", "IoU",
                "scale", "fingers", "ok");
  for (const auto& r : records) {
    const int p = r.cpu_silhouettes ? 0 : 1;
    const char* path = r.cpu_silhouettes ? "cpu" : "opengl";
    t.total[p] += r.seconds;
    t.worst[p] = std::max(t.worst[p], r.seconds);
    t.ok[p] += r.ok();
    ++t.count[p];
    list.push_back({{"seed", r.seed},
                    {"path", path},
                    {"seconds", r.seconds},
                    {"iou", r.iou},
                    {"scale_error", r.scale_error},
                    {"max_finger_error", r.max_finger_error},
                    {"ok", r.ok()}});
    if (!a.json)
      std::printf("%-6u %-7s %8.2f %7.3f %+7.1f%% %7.1f%%  %s\n", r.seed, path, r.seconds,
                  r.iou, 100 * r.scale_error, 100 * r.max_finger_error,
                  r.ok() ? "yes" : "NO");
  }
  PrintFitTotals(t, list, a.json);
  return 0;
}

int BenchRender(const BenchArgs& a) {
  const auto records = RunRenderBench(a.render);
  if (a.json) {
    Json list = Json::array();
    for (const auto& r : records)
      list.push_back({{"size", r.size},
                      {"output", r.output},
                      {"path", r.path},
                      {"threads", r.threads},
                      {"renders_per_s", std::round(r.renders_per_s)}});
    std::printf("%s\n", list.dump(2).c_str());
    return 0;
  }
  std::printf("%-6s %-11s %-7s %-8s %s\n", "size", "output", "path", "threads",
              "renders/s");
  for (size_t i = 0; i < records.size(); ++i) {
    const RenderBenchRecord& r = records[i];
    std::printf("%-6d %-11s %-7s %-8d %.0f", r.size, r.output.c_str(), r.path.c_str(),
                r.threads, r.renders_per_s);
    // The CPU silhouettes' record is followed by OpenGL's of the same case.
    if (r.path == "cpu" && i + 1 < records.size() && records[i + 1].path == "opengl")
      std::printf("  (%.2fx OpenGL's)", r.renders_per_s / records[i + 1].renders_per_s);
    std::printf("\n");
  }
  return 0;
}

}  // namespace
#endif

int RunBench(int argc, char** argv) {
#ifndef SLEIGHT_HAVE_BENCH
  std::fprintf(
      stderr,
      "sleight bench: error: built without benchmarks (SLEIGHT_BUILD_BENCH=OFF)\n");
  return 2;
#else
  CLI::App app(
      "Measure speed. Targets: render (renders a second), fit (seconds a photo, with "
      "the accuracy on rendered photos of known truth), synth (database samples a "
      "second), track "
      "(frames a second on 640x480 video; the classifiers compared at several database "
      "sizes), train "
      "(time and peak memory of training on a database), index (exact, tree and hnsw on "
      "the same "
      "projected features at several sizes: accuracy, queries/s, build time, memory).",
      "sleight bench");
  BenchArgs a;
  AddBenchOptions(app, &a);
  return RunCommand(app, argc, argv, [&] {
    if (a.target == "track") return BenchTrack(app, a);
    if (a.target == "train") return BenchTrain(app, a);
    if (a.target == "index") return BenchIndex(app, a);
    if (a.target == "synth") return BenchSynth(a);
    if (a.target == "fit") return BenchFit(a);
    if (a.target != "render")
      throw OptionError("bench: unknown target '" + a.target +
                        "' (render, fit, synth, track, train, index)");
    return BenchRender(a);
  });
#endif
}

}  // namespace sleight::cli
