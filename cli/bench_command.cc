// sleight bench: speed measurements (never timed assertions in tests).
#include <cstdio>
#include <cstring>

#include "cli/commands.h"
#include "cli/common.h"
#include "util/error.h"
#include "util/json_file.h"

#ifdef SLEIGHT_HAVE_BENCH
#include "bench/render_bench.h"
#endif

namespace sleight::cli {

int RunBench(int argc, char** argv) {
#ifndef SLEIGHT_HAVE_BENCH
  std::fprintf(stderr, "sleight bench: error: built without benchmarks (SLEIGHT_BUILD_BENCH=OFF)\n");
  return 2;
#else
  CLI::App app("Measure speed. Targets: render.", "sleight bench");
  std::string target;
  bool json = false;
  RenderBenchOptions options;
  app.add_option("target", target, "What to measure: render")->required();
  app.add_flag("--json", json, "Print a JSON list of records");
  app.add_option("--seconds", options.seconds_per_case, "Measuring time per record")->capture_default_str();
  app.add_option("--threads", options.max_threads, "Most threads to measure (0: all cores)")->capture_default_str();
  app.add_option("--seed", options.seed, "Seed of the random poses")->capture_default_str();
  return RunCommand(app, argc, argv, [&] {
    if (target != "render") throw OptionError("bench: unknown target '" + target + "' (render)");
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
