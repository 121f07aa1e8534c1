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

namespace {}  // namespace

int RunFit(int argc, char** argv) {
  CLI::App app(
      "Fit the hand model to one photo of the user's open hand; write a user profile.",
      "sleight fit");
  RigOptions rig_options;
  rig_options.AddTo(app, /*allow_auto=*/true);
  std::string photo, out_dir, report, library_path;
  FitProfileOptions options;
  int frame = -1;
  app.add_option("photo", photo,
                 "Photo of the open hand, palm to the camera (or a video, with --frame)")
      ->required();
  app.add_option("--frame", frame,
                 "The photo is a video: fit this frame of it (0 is the first)");
  app.add_option("--out", out_dir, "Profile folder to write")->required();
  app.add_option("--start", options.start, "Library configuration to start from")
      ->capture_default_str();
  app.add_option("--library", library_path,
                 "A pose library file to add to the built-in one");
  app.add_option("--report", report, "Write the fit's report as JSON");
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
  const FlagOfField flags{{"vertical_fov_deg", "--fov"},
                          {"distance_m", "--distance"},
                          {"size", "--texture-size"}};
  return RunCommand(app, argc, argv, flags, [&] {
    options.fit.Check();
    options.texture.Check();
    if (!report.empty()) CheckWritable(report);
    CheckWritableFolder(
        out_dir);  // an existing folder, or a new one in an existing parent
    if (app.count("--frame") > 0 && frame < 0)
      throw OptionError("--frame: must be 0 or more, got " + std::to_string(frame));
    // A video's frame is fitted from a temporary beside the profile folder,
    // and becomes the profile's photo.png only once the fit has succeeded:
    // a failed fit leaves no folder and changes no earlier photo.
    const fs::path parent = fs::path(out_dir).parent_path().empty()
                                ? fs::path(".")
                                : fs::path(out_dir).parent_path();
    RemovedUnlessKept frame_photo(
        frame >= 0 ? TemporaryPathFor((parent / "photo.png").string()) : "");
    const std::string frame_photo_final = (fs::path(out_dir) / "photo.png").string();
    if (frame >= 0) photo = ExtractFrame(photo, frame, frame_photo.path());
    const PoseLibrary library = LoadPoseLibrary(library_path);
    library.Get(options.start);  // an unknown start fails before any work
    options.library = &library;
    const bool either_hand = rig_options.hand == "auto";
    if (either_hand && !rig_options.rig_path.empty())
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
      result = FitProfileEitherHand(photo, right, left, options, progress, &other_iou);
    } else {
      const HandRig rig = rig_options.Load();
      options.rig = &rig;
      result = FitProfileFromPhoto(photo, options, progress);
    }
    bar.Finish();
    if (either_hand)
      std::printf("hand: %s (IoU %.3f; as the other hand %.3f)\n",
                  SideName(result.profile.hand), result.fit.summary.photo_iou, other_iou);
    for (const std::string& w : result.warnings)
      std::fprintf(stderr, "sleight fit: warning: %s\n", w.c_str());
    if (frame >= 0) result.profile.photo = frame_photo_final;
    result.profile.Write(out_dir);
    if (frame >= 0) {
      if (std::rename(frame_photo.path().c_str(), frame_photo_final.c_str()) != 0)
        throw FileError(frame_photo_final,
                        std::string("cannot write: ") + std::strerror(errno));
      frame_photo.Keep();
      photo = frame_photo_final;
    }
    WriteImage((fs::path(out_dir) / "overlay.png").string(),
               DrawFitOverlay(result.photo, result.fit.fitted_mask, result.photo_mask));
    WriteImage((fs::path(out_dir) / "mask.png").string(), result.photo_mask);
    const FitSummary& s = result.fit.summary;
    Json warnings = Json::array();
    for (const std::string& w : result.warnings) warnings.push_back(w);
    Json stages = Json::array();
    for (const std::string& line : s.stages) stages.push_back(line);
    const Json report_json = {{"photo", photo},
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
    if (!report.empty()) WriteJsonFile(report, report_json);
    std::printf("%s\nwrote %s (profile.json, texture.png, overlay.png, mask.png)\n",
                s.OneLine().c_str(), out_dir.c_str());
    return 0;
  });
}

}  // namespace sleight::cli
