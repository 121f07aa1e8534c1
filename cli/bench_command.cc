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
#include "bench/synth_bench.h"
#endif

namespace sleight::cli {

int RunBench(int argc, char** argv) {
#ifndef SLEIGHT_HAVE_BENCH
  std::fprintf(stderr, "sleight bench: error: built without benchmarks (SLEIGHT_BUILD_BENCH=OFF)\n");
  return 2;
#else
  CLI::App app("Measure speed. Targets: render (renders a second), fit (seconds a photo, with "
               "the accuracy on rendered photos of known truth), synth (database samples a second).",
               "sleight bench");
  std::string target;
  bool json = false;
  RenderBenchOptions options;
  app.add_option("target", target, "What to measure: render, fit or synth")->required();
  FitBenchOptions fit_options;
  long synth_samples = 8000;
  int synth_size = 128;
  app.add_option("--samples", synth_samples, "synth: samples to generate")->capture_default_str();
  app.add_option("--size", synth_size, "synth: image size")->capture_default_str();
  app.add_option("--photos", fit_options.photos, "fit: how many rendered photos")->capture_default_str();
  app.add_flag("--json", json, "Print a JSON list of records");
  app.add_option("--seconds", options.seconds_per_case, "Measuring time per record")->capture_default_str();
  app.add_option("--threads", options.max_threads, "Most threads to measure (0: all cores)")->capture_default_str();
  app.add_option("--seed", options.seed, "Seed of the random poses")->capture_default_str();
  return RunCommand(app, argc, argv, [&] {
    if (target == "synth") {
      const SynthBenchResult r = RunSynthBench(synth_samples, synth_size, options.max_threads);
      if (json) {
        std::printf("%s\n", Json{{"samples", r.samples}, {"size", r.size}, {"threads", r.threads},
                                 {"seconds", r.seconds}, {"samples_per_s", std::round(r.samples_per_s)}}.dump(2).c_str());
      } else {
        std::printf("%ld samples at %dx%d on %d threads in %.1f s: %.0f samples/s\n", r.samples, r.size,
                    r.size, r.threads, r.seconds, r.samples_per_s);
      }
      return 0;
    }
    if (target == "fit") {
      const auto records = RunFitBench(fit_options);
      Json list = Json::array();
      double total = 0, worst = 0;
      int ok = 0;
      if (!json) std::printf("%-6s %8s %7s %8s %8s  %s\n", "seed", "seconds", "IoU", "scale", "fingers", "ok");
      for (const auto& r : records) {
        total += r.seconds;
        worst = std::max(worst, r.seconds);
        ok += r.ok();
        list.push_back({{"seed", r.seed}, {"seconds", r.seconds}, {"iou", r.iou},
                        {"scale_error", r.scale_error}, {"max_finger_error", r.max_finger_error},
                        {"ok", r.ok()}});
        if (!json)
          std::printf("%-6u %8.2f %7.3f %+7.1f%% %7.1f%%  %s\n", r.seed, r.seconds, r.iou,
                      100 * r.scale_error, 100 * r.max_finger_error, r.ok() ? "yes" : "NO");
      }
      if (json) {
        std::printf("%s\n", Json{{"photos", list}, {"seconds_per_photo", total / records.size()},
                                 {"worst_seconds", worst}, {"ok", ok}}.dump(2).c_str());
      } else {
        std::printf("%d/%zu within IoU >= 0.95, scale 5%%, fingers 8%%; %.2f s per photo (worst %.2f), one thread\n",
                    ok, records.size(), total / records.size(), worst);
      }
      return 0;
    }
    if (target != "render") throw OptionError("bench: unknown target '" + target + "' (render, fit, synth)");
    const auto records = RunRenderBench(options);
    if (json) {
      Json list = Json::array();
      for (const auto& r : records)
        list.push_back({{"size", r.size}, {"output", r.output}, {"threads", r.threads},
                        {"renders_per_s", std::round(r.renders_per_s)}});
      std::printf("%s\n", list.dump(2).c_str());
    } else {
      std::printf("%-6s %-11s %-8s %s\n", "size", "output", "threads", "renders/s");
      for (const auto& r : records)
        std::printf("%-6d %-11s %-8d %.0f\n", r.size, r.output.c_str(), r.threads, r.renders_per_s);
    }
    return 0;
  });
#endif
}

}  // namespace sleight::cli
