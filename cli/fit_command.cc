// sleight fit: a user profile from one photo of the open hand.
#include <cstdio>
#include <optional>

#include "cli/commands.h"
#include "cli/common.h"
#include "eval/fit_pipeline.h"
#include "fit/photo_fit.h"
#include "models/rig_loader.h"
#include "util/error.h"
#include "util/progress.h"

namespace sleight::cli {

namespace {

// fit's options, as typed.
struct FitArgs {
  RigOptions rig;
  std::string photo, out_dir, report, library_path;
  FitProfileOptions options;
  FitterFlags fitter;
  int frame = -1;
};

void AddFitOptions(CLI::App& app, FitArgs* a) {
  FitProfileOptions& options = a->options;
  app.add_option("photo", a->photo,
                 "Photo of the open hand, palm to the camera (or a video, with --frame)")
      ->required();
  app.add_option("--frame", a->frame,
                 "The photo is a video: fit this frame of it (0 is the first)");
  app.add_option("--out", a->out_dir, "Profile folder to write")->required();
  app.add_option("--start", options.start, "Library configuration to start from")
      ->capture_default_str();
  app.add_option("--library", a->library_path,
                 "A pose library file to add to the built-in one");
  app.add_option("--report", a->report, "Write the fit's report as JSON");
  app.add_option("--fov", options.fit.camera.vertical_fov_deg,
                 "The photo's vertical field of view, degrees")
      ->capture_default_str();
  app.add_option("--distance", options.fit.camera.distance_m,
                 "Distance from the camera to the hand, metres")
      ->capture_default_str();
  a->fitter.AddTo(app, &options.fit);
  app.add_option("--texture-size", options.texture.size,
                 "Texture width and height, pixels")
      ->capture_default_str();
}

// The hand of --hand and --rig, or none with --hand auto (both fitted).
std::optional<HandRig> RigOfOptions(const RigOptions& rig) {
  if (rig.hand != "auto") return rig.Load();
  if (!rig.rig_path.empty())
    throw OptionError("--hand auto: give left or right with --rig");
  return std::nullopt;
}

int Fit(const CLI::App& app, FitArgs& a) {
  if (app.count("--frame") > 0 && a.frame < 0)
    throw OptionError("--frame: must be 0 or more, got " + std::to_string(a.frame));
  a.fitter.Resolve(&a.options.fit);
  a.options.fit.Check();  // before the photo is read
  const std::optional<HandRig> rig = RigOfOptions(a.rig);
  FitPipelineOptions o;
  o.photo = a.photo;
  o.frame = a.frame;
  o.out = a.out_dir;
  o.report = a.report;
  o.library_path = a.library_path;
  o.rig = rig ? &*rig : nullptr;
  o.profile = a.options;
  Progress bar("fit", o.profile.fit.max_evaluations * (rig ? 1 : 2));
  const FitPipelineSummary s =
      RunFitPipeline(o, [&](int, int n, double, double) { bar.Set(n); });
  bar.Finish();
  for (const std::string& w : s.result.warnings)
    std::fprintf(stderr, "sleight fit: warning: %s\n", w.c_str());
  for (const std::string& line : s.Lines()) std::printf("%s\n", line.c_str());
  return 0;
}

}  // namespace

int RunFit(int argc, char** argv) {
  CLI::App app(
      "Fit the hand model to one photo of the user's open hand; write a user profile.",
      "sleight fit");
  FitArgs a;
  a.rig.AddTo(app, /*allow_auto=*/true);
  AddFitOptions(app, &a);
  const FlagOfField flags{{"vertical_fov_deg", "--fov"},
                          {"distance_m", "--distance"},
                          {"size", "--texture-size"}};
  return RunCommand(app, argc, argv, flags, [&] { return Fit(app, a); });
}

}  // namespace sleight::cli
