// sleight fit: a user profile from one photo of the open hand.
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "cli/commands.h"
#include "cli/common.h"
#include "fit/hand_fitter.h"
#include "fit/skin_segmentation.h"
#include "fit/texture_projection.h"
#include "fit/user_profile.h"
#include "models/pose_library.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/json_file.h"
#include "util/progress.h"

namespace sleight::cli {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxWorkingSide = 1024;  // larger photos are fitted on a scaled copy

Image8 Downscale(const Image8& image, int max_side) {
  const int side = std::max(image.width, image.height);
  if (side <= max_side) return image;
  const double s = double(max_side) / side;
  const int w = std::max(1, int(image.width * s)), h = std::max(1, int(image.height * s));
  cv::Mat in(image.height, image.width, CV_8UC(image.channels), const_cast<uint8_t*>(image.pixels.data()));
  cv::Mat out;
  cv::resize(in, out, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  Image8 result(w, h, image.channels);
  std::memcpy(result.pixels.data(), out.data, result.pixels.size());
  return result;
}

}  // namespace

FitProfileResult FitProfileFromPhoto(const std::string& photo_path, const FitProfileOptions& options,
                                     const FitProgress& progress) {
  FitProfileResult out;
  const Image8 original = ReadImage8(photo_path, 3);
  if (original.width < 32 || original.height < 32)
    throw FileError(photo_path, "image too small to fit (" + std::to_string(original.width) + "x" +
                                    std::to_string(original.height) + ")");
  const Image8 photo = Downscale(original, kMaxWorkingSide);
  if (photo.width != original.width)
    out.warnings.push_back("photo scaled from " + std::to_string(original.width) + "x" +
                           std::to_string(original.height) + " to " + std::to_string(photo.width) +
                           "x" + std::to_string(photo.height) + " for fitting");
  Segmentation segmentation = SegmentSkin(photo);
  if (segmentation.mask.empty() || segmentation.area_fraction < 0.01)
    throw FileError(photo_path, segmentation.warning.empty() ? "no hand found" : segmentation.warning);
  if (!segmentation.warning.empty()) out.warnings.push_back(segmentation.warning);

  const HandRig& rig = *options.rig;
  const HandPose start = options.library->Get(options.start).pose;
  out.fit = FitHand(rig, segmentation.mask, start, options.fit, progress);
  const ProjectedTexture texture = ProjectTexture(
      rig, out.fit.shape, out.fit.pose, out.fit.camera, photo, segmentation.mask,
      glm::dvec3(segmentation.skin.mean_rgb[0], segmentation.skin.mean_rgb[1], segmentation.skin.mean_rgb[2]),
      options.texture);
  if (out.fit.summary.photo_iou < 0.8)
    out.warnings.push_back("poor fit: IoU " + std::to_string(out.fit.summary.photo_iou) +
                           " (is it an open hand facing the camera?)");

  UserProfile& p = out.profile;
  p.hand = rig.side;
  p.shape = out.fit.shape;
  p.fitted_pose = out.fit.pose;
  p.skin = segmentation.skin;
  p.camera = options.fit.camera;
  p.photo = photo_path;
  p.photo_width = photo.width;
  p.photo_height = photo.height;
  p.texture = texture.rgb;
  p.texture_coverage = texture.coverage;
  p.iou = out.fit.summary.photo_iou;
  p.evaluations = out.fit.summary.evaluations;
  p.seconds = out.fit.summary.seconds;
  p.termination = out.fit.summary.termination;
  p.warnings = out.warnings;
  out.photo = photo;
  out.photo_mask = segmentation.mask;
  return out;
}

int RunFit(int argc, char** argv) {
  CLI::App app("Fit the hand model to one photo of the user's open hand; write a user profile.",
               "sleight fit");
  RigOptions rig_options;
  rig_options.AddTo(app);
  std::string photo, out_dir, report, library_path;
  FitProfileOptions options;
  app.add_option("photo", photo, "Photo of the open hand, palm to the camera")->required();
  app.add_option("--out", out_dir, "Profile folder to write")->required();
  app.add_option("--start", options.start, "Library configuration to start from")->capture_default_str();
  app.add_option("--library", library_path, "A pose library file to add to the built-in one");
  app.add_option("--report", report, "Write the fit's report as JSON");
  app.add_option("--fov", options.fit.camera.vertical_fov_deg, "The photo's vertical field of view, degrees")->capture_default_str();
  app.add_option("--distance", options.fit.camera.distance_m, "Distance from the camera to the hand, metres")->capture_default_str();
  app.add_option("--restarts", options.fit.restarts, "Extra starts at the finest resolution")->capture_default_str();
  app.add_option("--max-evaluations", options.fit.max_evaluations, "Silhouette evaluations in all")->capture_default_str();
  app.add_option("--seed", options.fit.seed, "Seed of the restarts")->capture_default_str();
  app.add_option("--texture-size", options.texture.size, "Texture width and height, pixels")->capture_default_str();
  return RunCommand(app, argc, argv, [&] {
    options.fit.Check();
    options.texture.Check();
    if (!report.empty()) CheckWritable(report);
    if (fs::exists(out_dir)) {
      if (!fs::is_directory(out_dir)) throw FileError(out_dir, "exists and is not a folder");
      CheckWritable((fs::path(out_dir) / "profile.json").string());
    } else {
      CheckWritable(out_dir);  // its parent folder must exist and be writable
    }
    const PoseLibrary library = LoadPoseLibrary(library_path);
    library.Get(options.start);  // an unknown start fails before any work
    const HandRig rig = rig_options.Load();
    options.rig = &rig;
    options.library = &library;
    Progress bar("fit", options.fit.max_evaluations);
    int last = 0;
    const FitProfileResult result = FitProfileFromPhoto(photo, options, [&](int, int n, double, double) {
      bar.Add(n - last);
      last = n;
    });
    bar.Finish();
    for (const std::string& w : result.warnings) std::fprintf(stderr, "sleight fit: warning: %s\n", w.c_str());
    result.profile.Write(out_dir);
    WriteImage((fs::path(out_dir) / "overlay.png").string(),
               DrawFitOverlay(result.photo, result.fit.fitted_mask, result.photo_mask));
    WriteImage((fs::path(out_dir) / "mask.png").string(), result.photo_mask);
    const FitSummary& s = result.fit.summary;
    Json warnings = Json::array();
    for (const std::string& w : result.warnings) warnings.push_back(w);
    Json stages = Json::array();
    for (const std::string& line : s.stages) stages.push_back(line);
    const Json report_json = {{"photo", photo}, {"iou", s.photo_iou}, {"iou_at_fit_resolution", s.final_iou},
                              {"initial_iou", s.initial_iou}, {"evaluations", s.evaluations},
                              {"seconds", s.seconds}, {"termination", s.termination},
                              {"initial_cost", s.initial_cost}, {"final_cost", s.final_cost},
                              {"stages", stages}, {"texture_coverage", result.profile.texture_coverage},
                              {"warnings", warnings}};
    if (!report.empty()) WriteJsonFile(report, report_json);
    std::printf("%s\nwrote %s (profile.json, texture.png, overlay.png, mask.png)\n", s.OneLine().c_str(),
                out_dir.c_str());
    return 0;
  });
}

}  // namespace sleight::cli
