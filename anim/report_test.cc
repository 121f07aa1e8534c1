#include "anim/report.h"

#include <gtest/gtest.h>

namespace sleight {
namespace {

// Dark where the plot draws ink: a tick, a label, the series.
bool Inked(const Image8& image, int x, int y) {
  return image.at(x, y, 0) < 128 && image.at(x, y, 1) < 128 && image.at(x, y, 2) < 128;
}

TEST(PlotSeries, AxesHaveLabelledTicks) {
  // #15 item 7: ticks on both axes and their units, no "frame / frame".
  std::vector<double> values(100);
  for (size_t i = 0; i < values.size(); ++i)
    values[i] = 0.006 * double(i);  // 0 .. 0.59 hand sizes
  const Image8 plot = PlotSeries(values, "median keypoint error per frame", "hand sizes",
                                 "frame", 720, 240);
  ASSERT_EQ(plot.width, 720);
  ASSERT_EQ(plot.height, 240);
  // The x axis (56 px from the left, 16 from the right, 44 from the bottom)
  // ticks every 10 frames: frame 10 at x 121, none at frame 5 (x 89).
  const int below_axis = 240 - 44 + 2;
  EXPECT_TRUE(Inked(plot, 56 + 648 * 10 / 99, below_axis));
  EXPECT_FALSE(Inked(plot, 56 + 648 * 5 / 99, below_axis));
  // Tick labels under the axis, and the unit below them, centred.
  int label_ink = 0, unit_ink = 0;
  for (int y = below_axis + 4; y < below_axis + 18; ++y)
    for (int x = 100; x < 140; ++x) label_ink += Inked(plot, x, y);
  for (int y = 240 - 20; y < 240; ++y)
    for (int x = 330; x < 400; ++x) unit_ink += Inked(plot, x, y);
  EXPECT_GT(label_ink, 5);
  EXPECT_GT(unit_ink, 5);
  // Y tick labels left of the axis at several heights (0, 0.1, ... 0.6).
  int rows_with_labels = 0;
  for (int y = 40; y < 200; y += 4) {
    int ink = 0;
    for (int x = 0; x < 50; ++x) ink += Inked(plot, x, y);
    rows_with_labels += ink > 0;
  }
  EXPECT_GE(rows_with_labels, 5);
}

}  // namespace
}  // namespace sleight
