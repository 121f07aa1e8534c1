// Finding the hand in a photo by its skin colour (paper, sections 2 and 4):
// Gaussian smoothing, a skin likelihood in chrominance, threshold,
// morphological closing, the largest connected component; then the colour
// model is refined on the photo itself with GrabCut seeded by the prior.
// The fitter and the tracker share it.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "util/image.h"
#include "util/json_file.h"

namespace sleight {

// The colours of a photo's background as a coarse histogram in (Y, Cr, Cb).
// A wooden floor or a cardboard box can share skin's chrominance at another
// brightness; where the photo's background was likelier than its hand, the
// tracker's skin detector says "not skin".
struct BackgroundColors {
  static constexpr int kYBins = 16, kCBins = 32;  // Y / 16, Cr / 8, Cb / 8
  static constexpr int kBins = kYBins * kCBins * kCBins;
  std::vector<float> fraction;  // kBins, summing to 1; empty: no background known
  double hand_fraction = 0;     // of the photo: the prior odds of skin
  static int Bin(int y, int cr, int cb) {
    return ((y >> 4) * kCBins + (cr >> 3)) * kCBins + (cb >> 3);
  }
};

// A Gaussian in (Cr, Cb) of YCrCb (OpenCV's 8-bit scaling).
struct SkinColorModel {
  // The prior: the centre of Chai and Ngan's skin ranges (Cr 133-173, Cb
  // 77-127; IEEE Trans. CSVT 9(4), 1999), with spreads narrower than those
  // ranges so that grey and white walls (Cr = Cb = 128) fall outside.
  double mean_cr = 153.0, mean_cb = 102.0;
  double var_cr = 64.0, var_cb = 100.0, cov_crcb = 0.0;
  double mean_rgb[3] = {200, 150, 130};  // mean skin colour, 0..255 (texture fill)

  BackgroundColors background;  // of the photo the model was refined on

  // Squared Mahalanobis distance of a colour from the model.
  double Distance2(double cr, double cb) const;
  // Whether the photo's background was likelier than skin for this colour:
  // its share of the background times its odds against the Gaussian's share
  // of the hand (brightness taken as uniform). False without a background.
  // `y_spread` brightness bins (of 16 levels) either side count as the
  // colour's own: a video's exposure drifts from the photo's.
  bool BackgroundLikelier(int y, int cr, int cb, int y_spread = 0) const;
  void Check() const;  // OptionError for a non-positive-definite covariance
};

Json SkinModelToJson(const SkinColorModel& model);
SkinColorModel SkinModelFromJson(const JsonView& json);

struct SegmentationOptions {
  double blur_sigma_px = 2.0;    // the paper's Gaussian, sigma 2 pixels
  double prior_threshold = 9.0;  // squared Mahalanobis distance (3 sigma) counted as skin
  int closing_radius_px = 3;     // morphological closing, scaled to a 400-pixel image
  bool refine_with_grabcut = true;  // refine on the photo itself
  int grabcut_iterations = 3;
  // GrabCut works on the window around the hand's uncertain region,
  // scaled down so that the window's longer side is at most this many
  // pixels (0: the whole photo at full size). Most of a photo's
  // segmentation time is GrabCut, which grows with the pixels it labels.
  int grabcut_hand_side_px = 0;
  double min_area_fraction =
      0.01;  // a hand smaller than this fraction of the image is "no hand"
  // Faces found by OpenCV's cascade are erased from the skin before the
  // hand is chosen (fit/face_detector.h): the face of a person filming
  // themselves is skin of their colour, and often the largest.
  bool erase_faces = true;
  void Check() const;
};

struct Segmentation {
  Image8 mask;               // 255 on the hand (the largest skin component)
  SkinColorModel skin;       // refined on this photo
  double area_fraction = 0;  // of the image
  int components = 0;        // skin components of at least a tenth of the largest's area
  int faces = 0;             // faces erased from the skin
  std::string warning;       // e.g. "two hands?"; empty if none
};

// A photo without a hand is a normal outcome (the tracker meets many), so
// it gives an empty mask and a `warning`, not an exception: no skin of at
// least min_area_fraction, an image under 32 pixels a side (too small to
// hold a hand), or skin that touches all four borders or covers over 90%
// of the image (a wall, or skin filling the view: SpansTheImage). `rgb`
// must have three channels.
Segmentation SegmentSkin(const Image8& rgb, const SkinColorModel& prior = {},
                         const SegmentationOptions& options = {});

// Whether a skin region is no hand because it spans the image: it touches
// all four borders, or covers more than `max_fraction` of it. A hand held
// up to a camera enters from one border, at most three.
bool SpansTheImage(const cv::Rect& box, double area_px, const cv::Size& image,
                   double max_fraction = 0.9);

}  // namespace sleight
