// Contact sheets: images laid out in a labelled grid, and the standard sheet
// of poses times views that `sleight sheet` and the demo draw.
#pragma once

#include <string>
#include <vector>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "render/renderer.h"
#include "util/image.h"

namespace sleight {

struct SheetTile {
  Image8 image;         // grey or RGB; all tiles the same size
  std::string caption;  // drawn under the tile
};

// The memory a sheet of `tiles` RGB tiles of width x height takes while it
// is made (the tiles and the sheet, about twice the tiles' pixels), and the
// most any sheet may ask for. CheckSheetMemory throws an OptionError naming
// `what` (the fields that set the size, e.g. "poses x yaw_views_deg at
// tile_size", each one of `fields`) with the figure, before any work.
inline constexpr double kMaxSheetBytes = 2.0 * (1 << 30);
double SheetBytes(long tiles, int width, int height);
void CheckSheetMemory(long tiles, int width, int height, const std::string& what,
                      const std::vector<std::string>& fields);

// Tiles in rows of `columns`, each captioned, with an optional title line.
// Returns an RGB image.
Image8 ComposeContactSheet(const std::vector<SheetTile>& tiles, int columns,
                           const std::string& title = "");

struct NamedPose {
  std::string name;
  HandPose pose;
};

struct PoseSheetOptions {
  std::vector<double> yaw_views_deg{-40, 0, 40};  // one column per view
  double pitch_deg = 0;                           // camera pitch for every view
  int tile_size = 160;                            // pixels per tile side
  HandShape shape;
  Appearance appearance{.skin_rgb = {0.87, 0.67, 0.55},
                        .texture = nullptr,
                        .background_rgb = {0.16, 0.18, 0.22}};
  Lighting lighting;
  int threads = 0;      // 0: one per core
  int max_columns = 8;  // poses with few views share a row up to this many tiles

  void Check() const;  // OptionError naming the bad field
};

// The centre of the posed skeleton's bounding box, where sheets aim the camera.
glm::dvec3 HandCentre(const HandRig& rig, const HandShape& shape, const HandPose& pose);

// Each pose's views side by side, captioned "name yaw"; several poses share
// a row when they have few views.
Image8 RenderPoseSheet(const HandRig& rig, const std::vector<NamedPose>& poses,
                       const PoseSheetOptions& options, const std::string& title = "");

}  // namespace sleight
