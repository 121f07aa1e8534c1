// The paper's invariant feature (section 4, figure 4): the grey hand masked
// by its silhouette, referred to its circum-circle (translation and scale),
// thresholded at its median and smoothed (lighting, edge placement), sampled
// at equidistant points on concentric circles, and reduced to the DFT
// magnitudes of each circle's samples (in-plane rotation).
//
// Beyond the paper, the same rings can sample the silhouette itself (a
// second channel that does not depend on lighting at all) and the grey
// image's detail, a coarse grid can hold the canonical silhouette, and a few
// values can describe the hand's absolute orientation in the image (which
// the rings discard, yet which tells h from u and p from k). The default
// (FeatureOptions::channels) is silhouette + detail + grid + orientation,
// the paper's grey rings left out: the best measured on real photos.
#pragma once

#include <string>
#include <vector>

#include "util/image.h"

namespace sleight {

struct Circle {
  double cx = 0, cy = 0, radius = 0;  // pixels
  // The circle's lowest image point (largest v): the paper's in-plane position
  // (section 2.1).
  double bottom_x() const { return cx; }
  double bottom_y() const { return cy + radius; }
};

// The smallest circle enclosing the mask, computed on its external contours'
// convex hull (the same circle as from every pixel, far faster: about
// 40 us against 1.5-18 ms measured here). Zero radius for an empty mask.
Circle CircumCircle(const Image8& mask);

// The ellipse with the mask's second moments (section 2.1's in-plane rotation).
struct Ellipse {
  double cx = 0, cy = 0;        // pixels
  double major = 0, minor = 0;  // full axis lengths, pixels
  // The major axis's direction as seen on the screen: degrees counter-
  // clockwise from the image's +u axis (v points down, so this is the
  // mathematical angle with y up), in [0, 180).
  double angle_deg = 0;
  double axis_ratio() const { return minor > 0 ? major / minor : 1.0; }
};
Ellipse MomentEllipse(const Image8& mask);

// Which rings make up the feature.
enum FeatureChannel : unsigned {
  kChannelGrey = 1,         // the paper's: median-thresholded grey inside the silhouette
  kChannelSilhouette = 2,   // the silhouette itself
  kChannelOrientation = 4,  // the hand's direction in the image (not rotation invariant)
  kChannelDetail =
      8,  // grey detail: the grey image less its local mean, thresholded at its median
  kChannelGrid =
      16,  // the canonical silhouette on a coarse grid (not rotation invariant)
  kChannelDetailGrid = 32,  // the detail image on the same grid (not rotation invariant)
};

struct FeatureOptions {
  int circles = 20;  // concentric circles, radii k/circles of the circum-radius
  int points_on_innermost =
      5;  // circle k has k times as many: 5 * (1 + ... + 20) = 1,050
  int canonical_radius_px = 32;  // the circum-circle is resampled to this radius
  double smoothing_width_px =
      6.0;  // the paper's six-pixel Gaussian (full width at half maximum)
  // The default is the best measured on real photos (README, "Letters on
  // real photos"); Paper() is the paper's.
  unsigned channels =
      kChannelSilhouette | kChannelDetail | kChannelGrid | kChannelOrientation;
  double orientation_weight =
      0.5;             // of the orientation values, relative to a ring channel's norm
  int grid_size = 12;  // the grid channel's cells per side
  double grid_weight = 1.5;  // of the grid channel, relative to a ring channel
  double detail_scale =
      0.08;  // the local mean's Gaussian sigma, as a fraction of the circum-radius
  // Each ring channel scaled to unit length, so that neither dominates and
  // the overall contrast of the hand does not count.
  bool normalise_channels = true;

  // The paper's feature exactly: grey rings only, not normalised.
  static FeatureOptions Paper();
  void Check() const;       // OptionError naming the field
  int ring_values() const;  // values per ring channel (1,050 by default)
  int dimension() const;    // values per feature
  // "grey+silhouette+orientation"; and back (OptionError for an unknown name).
  std::string ChannelNames() const;
  static unsigned ParseChannels(const std::string& names);
};

// The feature of a grey image and its hand mask (same size). Empty if the
// mask is. The image may be larger than the hand: only the circum-circle's
// square is read.
std::vector<float> InvariantFeature(const Image8& grey, const Image8& mask,
                                    const FeatureOptions& options = {});

// The feature of the same hand mirrored left to right, from the feature
// itself: the rings' DFT magnitudes do not change (a mirrored circle is the
// same samples in reverse order), the grids' columns swap, and the
// orientation's angle and horizontal offset change sign. A silhouette
// mirrored is the hand seen from the other side, turned 180 degrees about
// the camera's vertical axis (exactly so under orthographic projection):
// how a database of palm views answers for the back of the hand (issue 14).
// Empty in, empty out.
std::vector<float> MirroredFeature(const std::vector<float>& feature,
                                   const FeatureOptions& options);

}  // namespace sleight
