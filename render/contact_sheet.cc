#include "render/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "models/kinematics.h"
#include "render/render_pool.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {
namespace {

constexpr int kCaptionHeight = 18;
constexpr int kTitleHeight = 26;
constexpr int kGap = 4;

cv::Mat AsRgbMat(const Image8& image) {
  cv::Mat view(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
               const_cast<uint8_t*>(image.pixels.data()));
  cv::Mat rgb;
  if (image.channels == 1)
    cv::cvtColor(view, rgb, cv::COLOR_GRAY2RGB);
  else
    rgb = view.clone();
  return rgb;
}

void PutText(cv::Mat& canvas, const std::string& text, cv::Point origin, double scale) {
  cv::putText(canvas, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
}

}  // namespace

Image8 ComposeContactSheet(const std::vector<SheetTile>& tiles, int columns,
                           const std::string& title) {
  SLEIGHT_ASSERT(!tiles.empty() && columns > 0,
                 "a contact sheet needs tiles and columns");
  const int tile_w = tiles[0].image.width, tile_h = tiles[0].image.height;
  const int rows = int((tiles.size() + columns - 1) / columns);
  const int top = title.empty() ? kGap : kTitleHeight;
  const int width = columns * (tile_w + kGap) + kGap;
  const int height = top + rows * (tile_h + kCaptionHeight + kGap);
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(24, 24, 28));
  if (!title.empty()) PutText(canvas, title, {kGap + 2, 18}, 0.55);
  for (size_t i = 0; i < tiles.size(); ++i) {
    const SheetTile& tile = tiles[i];
    SLEIGHT_ASSERT(tile.image.width == tile_w && tile.image.height == tile_h,
                   "contact sheet tiles differ in size");
    const int x = kGap + int(i % columns) * (tile_w + kGap);
    const int y = top + int(i / columns) * (tile_h + kCaptionHeight + kGap);
    AsRgbMat(tile.image).copyTo(canvas(cv::Rect(x, y, tile_w, tile_h)));
    const double scale = std::min(0.45, 0.45 * tile_w / 120.0);
    PutText(canvas, tile.caption, {x + 2, y + tile_h + 13}, scale);
  }
  Image8 sheet(width, height, 3);
  std::memcpy(sheet.pixels.data(), canvas.data, sheet.pixels.size());
  return sheet;
}

glm::dvec3 HandCentre(const HandRig& rig, const HandShape& shape, const HandPose& pose) {
  const PosedSkeleton skeleton = PoseSkeleton(rig, shape, pose);
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (int j = 0; j < kNumJoints; ++j) {
    lo = glm::min(lo, skeleton.joint_in_world(j));
    hi = glm::max(hi, skeleton.joint_in_world(j));
  }
  return 0.5 * (lo + hi);
}

void PoseSheetOptions::Check() const {
  if (yaw_views_deg.empty())
    throw OptionError("yaw_views_deg", "give at least one yaw angle");
  for (double yaw : yaw_views_deg)
    if (std::abs(yaw) > 180)
      throw OptionError("yaw_views_deg", "yaw angles must be within [-180, 180]");
  if (std::abs(pitch_deg) > 89)
    throw OptionError("pitch_deg", "must be within [-89, 89]");
  if (tile_size < 16 || tile_size > 2048)
    throw OptionError("tile_size", "tile size must be 16..2048");
  if (max_columns < 1 || max_columns > 64)
    throw OptionError("max_columns", "must be 1..64");
  shape.Check();
  lighting.Check();
}

double SheetBytes(long tiles, int width, int height) {
  return 2.0 * 3 * double(tiles) * width * height;
}

void CheckSheetMemory(long tiles, int width, int height, const std::string& what,
                      const std::vector<std::string>& fields) {
  const double bytes = SheetBytes(tiles, width, height);
  if (bytes > kMaxSheetBytes)
    throw OptionError::Naming(
        what + ": " + std::to_string(tiles) + " tiles of " + std::to_string(width) + "x" +
            std::to_string(height) + " need about " +
            FormatNumber(std::round(bytes / 1e8) / 10) + " GB; at most " +
            FormatNumber(std::round(kMaxSheetBytes / 1e8) / 10) +
            " GB: fewer tiles or smaller ones",
        fields);
}

Image8 RenderPoseSheet(const HandRig& rig, const std::vector<NamedPose>& poses,
                       const PoseSheetOptions& options, const std::string& title) {
  options.Check();
  if (poses.empty()) throw OptionError("sheet: no poses to draw");
  const size_t views = options.yaw_views_deg.size();
  CheckSheetMemory(long(poses.size() * views), options.tile_size, options.tile_size,
                   "poses x yaw_views_deg at tile_size",
                   {"poses", "yaw_views_deg", "tile_size"});
  std::vector<SheetTile> tiles(poses.size() * views);
  RenderPool pool(rig, options.threads);
  pool.Run(
      tiles.size(),
      [&](size_t i) {
        RenderRequest request;
        request.pose = poses[i / views].pose;
        request.shape = options.shape;
        ViewPlacement view;
        view.target_in_world = HandCentre(rig, options.shape, request.pose);
        view.yaw_deg = options.yaw_views_deg[i % views];
        view.pitch_deg = options.pitch_deg;
        request.camera = MakeCamera(options.tile_size, options.tile_size, view);
        request.lighting = options.lighting;
        request.appearance = options.appearance;
        request.outputs = kOutputColor;
        return request;
      },
      [&](size_t i, RenderResult& result) {
        char caption[96];
        std::snprintf(caption, sizeof caption, "%s %+.0f", poses[i / views].name.c_str(),
                      options.yaw_views_deg[i % views]);
        tiles[i] = {std::move(result.color), caption};
      });
  // A pose's views stay side by side; short rows hold several poses.
  const int poses_per_row = std::max(1, options.max_columns / int(views));
  return ComposeContactSheet(
      tiles, int(views) * std::min<int>(poses_per_row, int(poses.size())), title);
}

}  // namespace sleight
