#include "render/silhouette_raster.h"

#include <gtest/gtest.h>

namespace sleight {
namespace {

// Clip coordinates of window point (x, y) of a width x height image, w = 1.
glm::vec4 Clip(double x, double y, int width, int height) {
  return {float(2 * x / width - 1), float(2 * y / height - 1), 0.0f, 1.0f};
}

long CoveredArea(const Image8& mask) {
  long area = 0;
  for (uint8_t m : mask.pixels) area += m == 255;
  return area;
}

TEST(RasterizeSilhouette, ASquareCoversThePixelsWhoseCentresItHolds) {
  // Window square [2, 6) x [1, 5), two clockwise triangles (front faces):
  // exactly pixels 2..5 by 1..4, the edges through no pixel centre.
  Image8 mask(8, 6, 1);
  const std::vector<glm::vec4> clip = {Clip(2, 1, 8, 6), Clip(2, 5, 8, 6),
                                       Clip(6, 5, 8, 6), Clip(6, 1, 8, 6)};
  ASSERT_TRUE(
      RasterizeSilhouette(clip, {0, 1, 2, 0, 2, 3}, /*cull_back_faces=*/true, &mask));
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x)
      EXPECT_EQ(mask.at(x, y), (x >= 2 && x < 6 && y >= 1 && y < 5) ? 255 : 0)
          << x << "," << y;
}

TEST(RasterizeSilhouette, ASharedEdgeThroughPixelCentresIsCoveredOnce) {
  // The square [0.5, 8.5) x [0.5, 8.5): its edges and its diagonal pass
  // through pixel centres. Each centre on the diagonal belongs to one half.
  const std::vector<glm::vec4> shifted = {Clip(0.5, 0.5, 8, 8), Clip(0.5, 8.5, 8, 8),
                                          Clip(8.5, 8.5, 8, 8), Clip(8.5, 0.5, 8, 8)};
  Image8 both(8, 8, 1), first(8, 8, 1), second(8, 8, 1);
  ASSERT_TRUE(RasterizeSilhouette(shifted, {0, 1, 2, 0, 2, 3}, true, &both));
  ASSERT_TRUE(RasterizeSilhouette(shifted, {0, 1, 2}, true, &first));
  ASSERT_TRUE(RasterizeSilhouette(shifted, {0, 2, 3}, true, &second));
  for (size_t i = 0; i < both.pixels.size(); ++i)
    EXPECT_FALSE(first.pixels[i] && second.pixels[i])
        << "pixel " << i << " covered twice";
  EXPECT_EQ(CoveredArea(first) + CoveredArea(second), CoveredArea(both));
  // Centres on a left edge count, on a bottom edge (the lowest window y) not:
  // all 8 columns, rows 1..7.
  EXPECT_EQ(CoveredArea(both), 8 * 7);
  for (int x = 0; x < 8; ++x) EXPECT_EQ(both.at(x, 0), 0);
}

TEST(RasterizeSilhouette, BackFacesAreSkippedOnlyWhenCulling) {
  const std::vector<glm::vec4> clip = {Clip(1, 1, 8, 8), Clip(7, 1, 8, 8),
                                       Clip(1, 7, 8, 8)};
  Image8 culled(8, 8, 1), drawn(8, 8, 1);
  // Counter-clockwise in window coordinates: a back face.
  ASSERT_TRUE(RasterizeSilhouette(clip, {0, 1, 2}, true, &culled));
  ASSERT_TRUE(RasterizeSilhouette(clip, {0, 1, 2}, false, &drawn));
  EXPECT_EQ(CoveredArea(culled), 0);
  EXPECT_GT(CoveredArea(drawn), 10);
}

TEST(RasterizeSilhouette, RefusesWhatOpenGlWouldClip) {
  Image8 mask(8, 8, 1);
  std::vector<glm::vec4> clip = {Clip(2, 1, 8, 8), Clip(2, 5, 8, 8), Clip(6, 5, 8, 8)};
  clip[1].w = -0.5f;  // behind the camera
  EXPECT_FALSE(RasterizeSilhouette(clip, {0, 1, 2}, true, &mask));
  clip[1] = Clip(2, 5, 8, 8);
  clip[1].z = 1.5f;  // beyond the far plane
  EXPECT_FALSE(RasterizeSilhouette(clip, {0, 1, 2}, true, &mask));
  clip[1] = Clip(2, 5, 8, 8);
  clip[1].x = 1e7f;  // far outside the image
  EXPECT_FALSE(RasterizeSilhouette(clip, {0, 1, 2}, true, &mask));
  EXPECT_EQ(CoveredArea(mask), 0);  // untouched
}

}  // namespace
}  // namespace sleight
