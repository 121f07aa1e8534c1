// sleight eval: evaluations on folders of real photos laid out like the
// Massey set (an index.csv of path, class, person, lighting, rep; eval/photo_index.h).
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/common.h"
#include "eval/fit_eval.h"
#include "fit/photo_fit.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/json_file.h"
#include "util/strings.h"

namespace sleight::cli {
namespace fs = std::filesystem;

namespace {

int RunEvalFit(int argc, char** argv) {
  CLI::App app(
      "Fit every photo of one class (the open hand, 5) and report the IoU of the fitted "
      "silhouette with the photo's mask.",
      "sleight eval fit");
  RigOptions rig_options;
  rig_options.AddTo(app);
  std::string data, label = "5", report;
  int limit = 0;
  FitProfileOptions options;
  app.add_option("--data", data, "Folder with index.csv")->required();
  app.add_option("--class", label, "Which class to fit")->capture_default_str();
  app.add_option("--limit", limit, "At most this many photos (0: all)")
      ->capture_default_str();
  app.add_option("--report", report, "Write the per-photo results as JSON");
  FitterFlags fitter;
  fitter.AddTo(app, &options.fit);
  return RunCommand(app, argc, argv, [&] {
    fitter.Resolve(&options.fit);
    if (!report.empty()) CheckWritable(report);
    FitEvalOptions o;
    o.data = data;
    o.label = label;
    o.limit = limit;
    o.fit = options;
    const HandRig rig = rig_options.Load();
    o.fit.rig = &rig;
    o.fit.library = &PoseLibrary::Builtin();
    FitEvalSummary summary;
    WithFlags({{"label", "--class"}, {"limit", "--limit"}},
              [&] { summary = EvaluateFit(o); });
    std::printf("%s\n", summary.Report().c_str());
    if (!report.empty()) WriteJsonFile(report, summary.ToJson());
    return 0;
  });
}

}  // namespace

int RunEval(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "fit") return RunEvalFit(argc - 1, argv + 1);
  if (argc >= 2 && std::string(argv[1]) == "letters")
    return RunEvalLettersCommand(argc - 1, argv + 1);
  if (argc >= 2 && std::string(argv[1]) == "video")
    return RunEvalVideo(argc - 1, argv + 1);
  std::fprintf(stderr, "sleight eval: error: expected fit, letters or video\n");
  return 2;
}

}  // namespace sleight::cli
