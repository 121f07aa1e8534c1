#include "render/contact_sheet.h"

#include <gtest/gtest.h>

#include "models/basic_poses.h"
#include "models/rig_loader.h"
#include "util/error.h"

namespace sleight {
namespace {

TEST(ContactSheet, TilesAreCopiedIntoAGrid) {
  std::vector<SheetTile> tiles;
  for (int i = 0; i < 5; ++i) {
    Image8 tile(20, 10, 1, uint8_t(40 * i + 10));
    tiles.push_back({tile, "t" + std::to_string(i)});
  }
  const Image8 sheet = ComposeContactSheet(tiles, 3);
  EXPECT_EQ(sheet.channels, 3);
  EXPECT_EQ(sheet.width, 3 * (20 + 4) + 4);
  EXPECT_EQ(sheet.height, 4 + 2 * (10 + 18 + 4));
  // The centre of tile 4 (row 1, column 1) has its grey value in every channel.
  const int x = 4 + 1 * 24 + 10, y = 4 + 1 * 32 + 5;
  for (int c = 0; c < 3; ++c) EXPECT_EQ(sheet.at(x, y, c), 170);
}

TEST(ContactSheet, PoseSheetHasOneTilePerPoseAndView) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  PoseSheetOptions options;
  options.tile_size = 48;
  options.yaw_views_deg = {-30, 30};
  options.threads = 2;
  options.max_columns = 2;  // one pose (two views) a row
  const Image8 sheet = RenderPoseSheet(
      rig, {{"rest", BasicPose("rest")}, {"fist", BasicPose("fist")}}, options);
  EXPECT_EQ(sheet.width, 2 * (48 + 4) + 4);
  EXPECT_EQ(sheet.height, 4 + 2 * (48 + 18 + 4));
  // Every tile shows skin: some pixel far from the grey background.
  for (int tile = 0; tile < 4; ++tile) {
    const int x0 = 4 + (tile % 2) * 52, y0 = 4 + (tile / 2) * 70;
    int skin = 0;
    for (int y = y0; y < y0 + 48; ++y)
      for (int x = x0; x < x0 + 48; ++x) skin += sheet.at(x, y, 0) > 120;
    EXPECT_GT(skin, 100) << tile;
  }
  options.yaw_views_deg = {};
  EXPECT_THROW(RenderPoseSheet(rig, {{"rest", BasicPose("rest")}}, options), OptionError);
}

}  // namespace
}  // namespace sleight
