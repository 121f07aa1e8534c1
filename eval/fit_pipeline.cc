#include "eval/fit_pipeline.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "fit/hand_fitter.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "track/video.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace fs = std::filesystem;

namespace {

// A path removed when it goes out of scope unless kept (the video's frame,
// until the fit has succeeded).
class RemovedUnlessKept {
 public:
  explicit RemovedUnlessKept(std::string path) : path_(std::move(path)) {}
  ~RemovedUnlessKept() {
    if (path_.empty() || kept_) return;
    std::error_code ignored;
    fs::remove(path_, ignored);
  }
  RemovedUnlessKept(const RemovedUnlessKept&) = delete;
  RemovedUnlessKept& operator=(const RemovedUnlessKept&) = delete;
  const std::string& path() const { return path_; }
  void Keep() { kept_ = true; }

 private:
  std::string path_;
  bool kept_ = false;
};

// The fit of the rig given, or of both default rigs.
FitProfileResult FitEitherOrGiven(const FitPipelineOptions& o,
                                  const FitProgress& progress, double* other_iou) {
  if (o.rig != nullptr) {
    FitProfileOptions options = o.profile;
    options.rig = o.rig;
    return FitProfileFromPhoto(o.photo, options, progress);
  }
  const HandRig right = LoadDefaultRig(Side::kRight), left = LoadDefaultRig(Side::kLeft);
  return FitProfileEitherHand(o.photo, right, left, o.profile, progress, other_iou);
}

}  // namespace

void FitPipelineOptions::Check() const {
  if (photo.empty()) throw OptionError("photo", "the photo (or video) is required");
  if (out.empty()) throw OptionError("out", "the profile folder is required");
  profile.fit.Check();
  profile.texture.Check();
}

std::string ExtractVideoFrame(const std::string& video, int index,
                              const std::string& path) {
  VideoReader reader(video);
  Image8 rgb;
  for (int i = 0; i <= index; ++i)
    if (!reader.Read(&rgb))
      throw OptionError("frame", video + " has only " + std::to_string(i) + " frames");
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  WriteImage(path, rgb);
  return path;
}

void WriteProfileFolder(const FitProfileResult& result, const std::string& dir) {
  result.profile.Write(dir);
  WriteImage((fs::path(dir) / "overlay.png").string(),
             DrawFitOverlay(result.photo, result.fit.fitted_mask, result.photo_mask));
  WriteImage((fs::path(dir) / "mask.png").string(), result.photo_mask);
}

FitPipelineSummary RunFitPipeline(FitPipelineOptions o, const FitProgress& progress) {
  o.Check();
  if (!o.report.empty()) CheckWritable(o.report);
  CheckWritableFolder(o.out);  // an existing folder, or a new one in an existing parent
  // A video's frame is fitted from a temporary beside the profile folder,
  // and becomes the profile's photo.png only once the fit has succeeded:
  // a failed fit leaves no folder and changes no earlier photo.
  const fs::path parent = fs::path(o.out).parent_path().empty()
                              ? fs::path(".")
                              : fs::path(o.out).parent_path();
  RemovedUnlessKept frame_photo(
      o.frame >= 0 ? TemporaryPathFor((parent / "photo.png").string()) : "");
  if (o.frame >= 0) o.photo = ExtractVideoFrame(o.photo, o.frame, frame_photo.path());
  const PoseLibrary library = LoadPoseLibrary(o.library_path);
  library.Get(o.profile.start);  // an unknown start fails before any work
  o.profile.library = &library;

  FitPipelineSummary s;
  s.out = o.out;
  s.either_hand = o.rig == nullptr;
  s.result = FitEitherOrGiven(o, progress, &s.other_iou);
  s.photo = o.photo;
  const std::string final_photo = (fs::path(o.out) / "photo.png").string();
  if (o.frame >= 0) s.result.profile.photo = final_photo;
  WriteProfileFolder(s.result, o.out);
  if (o.frame >= 0) {
    if (std::rename(frame_photo.path().c_str(), final_photo.c_str()) != 0)
      throw FileError(final_photo, std::string("cannot write: ") + std::strerror(errno));
    frame_photo.Keep();
    s.photo = final_photo;
  }
  if (!o.report.empty()) WriteJsonFile(o.report, s.ToJson());
  return s;
}

std::vector<std::string> FitPipelineSummary::Lines() const {
  std::vector<std::string> lines;
  char line[256];
  if (either_hand) {
    std::snprintf(line, sizeof line, "hand: %s (IoU %.3f; as the other hand %.3f)",
                  SideName(result.profile.hand), result.fit.summary.photo_iou, other_iou);
    lines.push_back(line);
  }
  lines.push_back(result.fit.summary.OneLine());
  lines.push_back("wrote " + out + " (profile.json, texture.png, overlay.png, mask.png)");
  return lines;
}

Json FitPipelineSummary::ToJson() const {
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

}  // namespace sleight
