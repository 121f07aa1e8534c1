#include "fit/photo_fit.h"

#include <cstring>
#include <opencv2/imgproc.hpp>

#include "fit/forearm.h"
#include "fit/skin_segmentation.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {

namespace {

constexpr int kMaxWorkingSide = 1024;  // larger photos are fitted on a scaled copy

Image8 Downscale(const Image8& image, int max_side) {
  const int side = std::max(image.width, image.height);
  if (side <= max_side) return image;
  const double s = double(max_side) / side;
  const int w = std::max(1, int(image.width * s)), h = std::max(1, int(image.height * s));
  cv::Mat in(image.height, image.width, CV_8UC(image.channels),
             const_cast<uint8_t*>(image.pixels.data()));
  cv::Mat out;
  cv::resize(in, out, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  Image8 result(w, h, image.channels);
  std::memcpy(result.pixels.data(), out.data, result.pixels.size());
  return result;
}

}  // namespace

FitProfileResult FitProfileFromPhoto(const std::string& photo_path,
                                     const FitProfileOptions& options,
                                     const FitProgress& progress) {
  FitProfileResult out;
  const Image8 original = ReadImage8(photo_path, 3);
  if (original.width < 32 || original.height < 32)
    throw FileError(photo_path, "image too small to fit (" +
                                    std::to_string(original.width) + "x" +
                                    std::to_string(original.height) + ")");
  const Image8 photo = Downscale(original, kMaxWorkingSide);
  if (photo.width != original.width)
    out.warnings.push_back("photo scaled from " + std::to_string(original.width) + "x" +
                           std::to_string(original.height) + " to " +
                           std::to_string(photo.width) + "x" +
                           std::to_string(photo.height) + " for fitting");
  Segmentation segmentation = SegmentSkin(photo);
  if (segmentation.mask.empty() || segmentation.area_fraction < 0.01)
    throw FileError(photo_path, segmentation.warning.empty() ? "no hand found"
                                                             : segmentation.warning);
  if (!segmentation.warning.empty()) out.warnings.push_back(segmentation.warning);
  if (options.forearm_cut_radii > 0 &&
      CutForearmOfFrameMask(&segmentation.mask, options.forearm_cut_radii))
    out.warnings.push_back(
        "the forearm entering across the photo's border was cut off at the wrist");

  const HandRig& rig = *options.rig;
  const HandPose start = options.library->Get(options.start).pose;
  out.fit = FitHand(rig, segmentation.mask, start, options.fit, progress);
  const ProjectedTexture texture = ProjectTexture(
      rig, out.fit.shape, out.fit.pose, out.fit.camera, photo, segmentation.mask,
      glm::dvec3(segmentation.skin.mean_rgb[0], segmentation.skin.mean_rgb[1],
                 segmentation.skin.mean_rgb[2]),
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

FitProfileResult FitProfileEitherHand(const std::string& photo_path, const HandRig& right,
                                      const HandRig& left, FitProfileOptions options,
                                      const FitProgress& progress, double* other_iou) {
  options.rig = &right;
  FitProfileResult best = FitProfileFromPhoto(photo_path, options, progress);
  const int first_evaluations = best.fit.summary.evaluations;
  options.rig = &left;
  FitProfileResult other = FitProfileFromPhoto(
      photo_path, options, [&](int stage, int n, double cost, double iou) {
        if (progress) progress(stage, first_evaluations + n, cost, iou);
      });
  if (other.fit.summary.photo_iou > best.fit.summary.photo_iou) std::swap(best, other);
  if (other_iou) *other_iou = other.fit.summary.photo_iou;
  return best;
}

}  // namespace sleight
