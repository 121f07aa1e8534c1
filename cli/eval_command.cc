// sleight eval: evaluations on folders of real photos laid out like
// ../shared/data/massey (an index.csv of path, class, person, lighting, rep, static_letter).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli/commands.h"
#include "cli/common.h"
#include "eval/photo_index.h"
#include "fit/photo_fit.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/json_file.h"
#include "util/progress.h"
#include "util/strings.h"

namespace sleight::cli {
namespace fs = std::filesystem;

namespace {

int RunEvalFit(int argc, char** argv) {
  CLI::App app("Fit every photo of one class (the open hand, 5) and report the IoU of the fitted "
               "silhouette with the photo's mask.", "sleight eval fit");
  RigOptions rig_options;
  rig_options.AddTo(app);
  std::string data, label = "5", report;
  int limit = 0;
  FitProfileOptions options;
  app.add_option("--data", data, "Folder with index.csv")->required();
  app.add_option("--class", label, "Which class to fit")->capture_default_str();
  app.add_option("--limit", limit, "At most this many photos (0: all)")->capture_default_str();
  app.add_option("--report", report, "Write the per-photo results as JSON");
  app.add_option("--seed", options.fit.seed, "Seed of the restarts")->capture_default_str()->check(SeedCheck());
  return RunCommand(app, argc, argv, [&] {
    if (!report.empty()) CheckWritable(report);
    if (limit < 0) throw OptionError("--limit: must be >= 0");
    std::vector<PhotoIndexRow> rows;
    for (const PhotoIndexRow& row : ReadPhotoIndex(data))
      if (row.label == label) rows.push_back(row);
    if (rows.empty()) throw OptionError("--class: no photos of class '" + label + "' in " + data);
    if (limit > 0 && int(rows.size()) > limit) rows.resize(limit);
    const PoseLibrary& library = PoseLibrary::Builtin();
    const HandRig rig = rig_options.Load();
    options.rig = &rig;
    options.library = &library;
    Progress bar("eval fit", long(rows.size()));
    std::vector<double> ious;
    Json results = Json::array();
    double seconds = 0;
    for (const PhotoIndexRow& row : rows) {
      Json item = {{"path", row.path}, {"person", row.person}, {"lighting", row.lighting}};
      try {
        const FitProfileResult r = FitProfileFromPhoto(row.path, options);
        ious.push_back(r.fit.summary.photo_iou);
        seconds += r.fit.summary.seconds;
        item["iou"] = r.fit.summary.photo_iou;
        item["seconds"] = r.fit.summary.seconds;
        item["evaluations"] = r.fit.summary.evaluations;
      } catch (const FileError& e) {
        ious.push_back(0);
        item["iou"] = 0;
        item["error"] = e.what();
      }
      results.push_back(item);
      bar.Add();
    }
    bar.Finish();
    std::vector<double> sorted = ious;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    std::printf("%zu photos of class %s: median IoU %.3f, worst %.3f, best %.3f, %.2f s per photo\n",
                sorted.size(), label.c_str(), median, sorted.front(), sorted.back(), seconds / sorted.size());
    if (!report.empty())
      WriteJsonFile(report, Json{{"class", label}, {"photos", int(sorted.size())}, {"median_iou", median},
                                 {"worst_iou", sorted.front()}, {"seconds_per_photo", seconds / sorted.size()},
                                 {"results", results}});
    return 0;
  });
}

}  // namespace

int RunEval(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "fit") return RunEvalFit(argc - 1, argv + 1);
  if (argc >= 2 && std::string(argv[1]) == "letters") return RunEvalLettersCommand(argc - 1, argv + 1);
  if (argc >= 2 && std::string(argv[1]) == "video") return RunEvalVideo(argc - 1, argv + 1);
  std::fprintf(stderr, "sleight eval: error: expected fit, letters or video\n");
  return 2;
}

}  // namespace sleight::cli
