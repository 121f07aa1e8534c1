#include "bench/synth_bench.h"

#include <unistd.h>

#include <filesystem>

#include "fit/user_profile.h"
#include "models/rig_loader.h"
#include "synth/generator.h"
#include "util/error.h"
#include "util/parallel.h"

namespace sleight {

SynthBenchResult RunSynthBench(long samples, int size, int threads, bool segment) {
  if (samples < 360 || samples > 10000000)
    throw OptionError("--samples: must be 360..10000000");
  SynthOptions options;
  options.size = size;
  options.threads = threads;
  options.segment = segment;
  options.per_view = int((samples + 359) / 360);  // 24 letters x 15 views
  options.Check();
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const UserProfile profile = SyntheticProfile(Side::kRight, 1);
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("sleight-bench-synth-" + std::to_string(::getpid())))
                              .string();
  std::filesystem::remove_all(dir);
  SynthReport report;
  try {
    report = GenerateDatabase(rig, profile, PoseLibrary::Builtin(), options, dir);
  } catch (...) {
    std::filesystem::remove_all(dir);
    throw;
  }
  std::filesystem::remove_all(dir);
  const int used = ThreadCount(threads);
  return {report.samples, size, used, report.seconds, report.samples_per_s};
}

}  // namespace sleight
