// Cutting the forearm off a skin region. The paper's regions are hands
// alone (section 2); in real footage the arm enters across the frame's
// border and joins the hand's region, while the renders the database and
// the fitter compare with end at the wrist.
#pragma once

#include <opencv2/core.hpp>

#include "util/image.h"

namespace sleight {

// Where the renders end, in palm radii beyond the palm's centre: measured on
// rendered hands with a drawn forearm (fit/forearm_test; 1.7-1.9 keep an
// IoU of 0.93-0.99 with the render for open, relaxed and closed hands).
constexpr double kForearmCutRadii = 1.8;

// The forearm cut of a region's mask: the palm is the largest inscribed
// circle not too far from the region's farthest point from where the arm
// enters (`entry`, in mask pixels, crossing the border `entry_width` pixels
// wide); everything beyond `cut_radii` palm radii from its centre towards
// the entry goes. Returns false, leaving the mask alone, if no palm is found
// or the entry is too narrow for an arm (fingers leaving the frame).
struct ForearmCut {
  double palm_x = 0, palm_y = 0, palm_radius = 0;  // mask pixels
  double entry_x = 0, entry_y = 0;
};
bool CutForearm(Image8* mask, double entry_x, double entry_y, double entry_width,
                double cut_radii, ForearmCut* cut = nullptr);

// Where the arm enters a component (in `box` pixels, `box` placing the
// component's crop in a frame of `frame` size): the widest crossing of the
// frame's border (a run of its pixels along the border, or two of
// comparable widths across a gap at most as wide as both together: a
// shadowed forearm), as the middle of its pixels and how many there are.
// False if it does not touch the border.
bool BorderEntry(const cv::Mat& component, const cv::Rect& box, cv::Size frame, double* x,
                 double* y, double* width);

// Both: the forearm cut of a whole-frame mask's component, if it enters
// across the border. The mask is changed in place; false if nothing was cut.
bool CutForearmOfFrameMask(Image8* mask, double cut_radii);

}  // namespace sleight
