// sleight fit: a user profile from one photo of the open hand.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "cli/commands.h"
#include "cli/common.h"
#include "fit/hand_fitter.h"
#include "fit/photo_fit.h"
#include "fit/skin_segmentation.h"
#include "fit/texture_projection.h"
#include "fit/user_profile.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "track/video.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/json_file.h"
#include "util/progress.h"

namespace sleight::cli {
namespace fs = std::filesystem;

namespace {

// fit's options, as typed.
struct FitArgs {
  RigOptions rig;
  std::string photo, out_dir, report, library_path;
  FitProfileOptions options;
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
  app.add_option("--restarts", options.fit.restarts,
                 "Extra starts at the finest resolution")
      ->capture_default_str();
  app.add_option("--max-evaluations", options.fit.max_evaluations,
                 "Silhouette evaluations in all")
      ->capture_default_str();
  app.add_option("--seed", options.fit.seed, "Seed of the restarts")
      ->capture_default_str()
      ->check(SeedCheck());
  app.add_option("--texture-size", options.texture.size,
                 "Texture width and height, pixels")
      ->capture_default_str();
}

// The fit with a progress bar: of the --hand given, or of both hands with
// --hand auto (printing which was kept).
FitProfileResult FitWithProgress(const FitArgs& a, FitProfileOptions options) {
  const bool either_hand = a.rig.hand == "auto";
  if (either_hand && !a.rig.rig_path.empty())
    throw OptionError("--hand auto: give left or right with --rig");
  Progress bar("fit", options.fit.max_evaluations * (either_hand ? 2 : 1));
  int last = 0;
  const FitProgress progress = [&](int, int n, double, double) {
    bar.Add(n - last);
    last = n;
  };
  FitProfileResult result;
  double other_iou = 0;
  if (either_hand) {
    const HandRig right = LoadDefaultRig(Side::kRight),
                  left = LoadDefaultRig(Side::kLeft);
    result = FitProfileEitherHand(a.photo, right, left, options, progress, &other_iou);
  } else {
    const HandRig rig = a.rig.Load();
    options.rig = &rig;
    result = FitProfileFromPhoto(a.photo, options, progress);
  }
  bar.Finish();
  if (either_hand)
    std::printf("hand: %s (IoU %.3f; as the other hand %.3f)\n",
                SideName(result.profile.hand), result.fit.summary.photo_iou, other_iou);
  return result;
}

// The report file (--report).
Json FitReportJson(const FitProfileResult& result, const std::string& photo) {
  const FitSummary& s = result.fit.summary;
  Json warnings = Json::array();
  for (const std::string& w : result.warnings) warnings.push_back(w);
  Json stages = Json::array();
  for (const std::string& line : s.stages) stages.push_back(line);
  return {{"photo", photo},
          {"iou", s.photo_iou},
          {"iou_at_fit_resolution", s.final_iou},
          {"initial_iou", s.initial_iou},
          {"evaluations", s.evaluations},
          {"seconds", s.seconds},
          {"termination", s.termination},
          {"initial_cost", s.initial_cost},
          {"final_cost", s.final_cost},
          {"stages", stages},
          {"texture_coverage", result.profile.texture_coverage},
          {"warnings", warnings}};
}

// The profile folder, its overlay and mask, and the video's frame moved in
// as its photo.png; returns the photo fitted as the report names it.
std::string WriteProfile(FitArgs& a, FitProfileResult& result,
                         RemovedUnlessKept& frame_photo) {
  const std::string frame_photo_final = (fs::path(a.out_dir) / "photo.png").string();
  if (a.frame >= 0) result.profile.photo = frame_photo_final;
  result.profile.Write(a.out_dir);
  std::string photo = a.photo;
  if (a.frame >= 0) {
    if (std::rename(frame_photo.path().c_str(), frame_photo_final.c_str()) != 0)
      throw FileError(frame_photo_final,
                      std::string("cannot write: ") + std::strerror(errno));
    frame_photo.Keep();
    photo = frame_photo_final;
  }
  WriteImage((fs::path(a.out_dir) / "overlay.png").string(),
             DrawFitOverlay(result.photo, result.fit.fitted_mask, result.photo_mask));
  WriteImage((fs::path(a.out_dir) / "mask.png").string(), result.photo_mask);
  return photo;
}

int Fit(const CLI::App& app, FitArgs& a) {
  FitProfileOptions& options = a.options;
  options.fit.Check();
  options.texture.Check();
  if (!a.report.empty()) CheckWritable(a.report);
  CheckWritableFolder(
      a.out_dir);  // an existing folder, or a new one in an existing parent
  if (app.count("--frame") > 0 && a.frame < 0)
    throw OptionError("--frame: must be 0 or more, got " + std::to_string(a.frame));
  // A video's frame is fitted from a temporary beside the profile folder,
  // and becomes the profile's photo.png only once the fit has succeeded:
  // a failed fit leaves no folder and changes no earlier photo.
  const fs::path parent = fs::path(a.out_dir).parent_path().empty()
                              ? fs::path(".")
                              : fs::path(a.out_dir).parent_path();
  RemovedUnlessKept frame_photo(
      a.frame >= 0 ? TemporaryPathFor((parent / "photo.png").string()) : "");
  if (a.frame >= 0) a.photo = ExtractFrame(a.photo, a.frame, frame_photo.path());
  const PoseLibrary library = LoadPoseLibrary(a.library_path);
  library.Get(options.start);  // an unknown start fails before any work
  options.library = &library;
  FitProfileResult result = FitWithProgress(a, options);
  for (const std::string& w : result.warnings)
    std::fprintf(stderr, "sleight fit: warning: %s\n", w.c_str());
  const std::string photo = WriteProfile(a, result, frame_photo);
  if (!a.report.empty()) WriteJsonFile(a.report, FitReportJson(result, photo));
  std::printf("%s\nwrote %s (profile.json, texture.png, overlay.png, mask.png)\n",
              result.fit.summary.OneLine().c_str(), a.out_dir.c_str());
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
