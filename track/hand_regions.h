// Hand regions in a frame (paper, sections 2 and 4): Gaussian smoothing
// (sigma 2), the user's skin likelihood, a threshold, morphological closing,
// connected components and a size filter; each region's circum-circle and
// ellipse. The video path is a lookup table on chrominance at a working
// resolution (hundreds of frames a second); still photos may use the
// fitter's slower segmentation with GrabCut refinement instead.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fit/face_detector.h"
#include "fit/forearm.h"
#include "fit/skin_segmentation.h"
#include "track/features.h"
#include "util/image.h"

namespace sleight {

struct RegionOptions {
  double blur_sigma_px = 2.0;   // the paper's Gaussian, in input pixels
  double skin_threshold = 9.0;  // squared Mahalanobis distance counted as skin
  double closing_fraction =
      0.0075;  // closing radius as a fraction of the image's larger side
  double min_area_fraction = 0.01;  // smaller components are not hands (section 2)
  double max_area_fraction = 0.9;   // nor is a frame that is all skin
  int max_regions = 1;              // the largest ones
  // Frames are reduced first so that their longer side is at most this (0:
  // never): 320x240 for a 640x480 frame, 180x320 for a 480x852 phone
  // frame, so that a frame's cost does not grow with its size or turn.
  int work_side = 320;
  // A region entering across the frame's border is a hand on its forearm:
  // cut it this many palm radii beyond the palm's centre, where the
  // database's renders end (0: never cut).
  double forearm_cut_radii = kForearmCutRadii;
  bool use_background =
      true;  // reject colours the profile photo's background made likelier
  // A background colour counts this many brightness bins (16 grey levels
  // each) either side of its own: a phone's exposure follows what it films,
  // and a wall a third brighter than in the profile's photo is not rejected
  // by its exact bin.
  int background_spread = 0;
  void Check() const;  // OptionError naming the field
};

// One candidate hand, in the input frame's pixels.
struct HandRegion {
  int x = 0, y = 0, width = 0, height = 0;  // bounding box
  double area_px = 0;
  Circle circle;
  Ellipse ellipse;
  // Grey image and mask of the box at the working resolution; the feature
  // needs nothing else.
  Image8 grey, mask;
  double work_scale = 1;       // working pixels per input pixel
  int work_x = 0, work_y = 0;  // the box's corner at the working resolution
};

// The fast skin classifier for video: a table on (Y / 16, Cr, Cb): the
// Gaussian's threshold, less the colours the profile photo's background
// made likelier.
class HandRegionFinder {
 public:
  HandRegionFinder(const SkinColorModel& skin, const RegionOptions& options = {});
  // Regions of an RGB frame, largest first; empty if no hand. The skin of
  // `faces` (found in this frame or a recent one, in its pixels) is erased
  // first where it has a face's pattern (EraseFaces); `faces_erased` gets
  // how many were.
  std::vector<HandRegion> Find(const Image8& rgb, const std::vector<FaceBox>& faces = {},
                               int* faces_erased = nullptr) const;
  const RegionOptions& options() const { return options_; }

 private:
  RegionOptions options_;
  std::vector<uint8_t> table_;  // [((y >> 4) * 256 + cr) * 256 + cb]: 255 skin, 0 not
};

// A region from a mask the caller already has (a rendered database image,
// a segmented photo): the largest component and its geometry.
HandRegion RegionFromMask(const Image8& grey, const Image8& mask);

// A still photo's hand by the fitter's segmentation (skin prior, GrabCut
// refinement): slower than the finder, better on a single image. Empty
// (area 0) if no hand was found; `warning` (optional) gets the
// segmentation's (why there is no hand, say).
HandRegion RegionOfPhoto(const Image8& rgb, const SkinColorModel& prior = {},
                         const SegmentationOptions& options = {},
                         std::string* warning = nullptr);

// The frame with each region drawn on it (a look at what the tracker
// sees): the outline in green, the circum-circle in yellow, the ellipse's
// major axis in magenta; `faces` whose skin was left out as red boxes.
// Reduced to `out_width` pixels wide if it is wider.
Image8 DrawRegions(const Image8& rgb, const std::vector<HandRegion>& regions,
                   int out_width = 0, const std::vector<FaceBox>& faces = {});

// Grey levels of an RGB image (ITU-R BT.601 luma).
Image8 GreyOf(const Image8& rgb);

}  // namespace sleight
