// The paper's invariant feature (section 4, figure 4): the grey hand masked
// by its silhouette, referred to its circum-circle (translation and scale),
// thresholded at its median and smoothed (lighting, edge placement), sampled
// at equidistant points on concentric circles, and reduced to the DFT
// magnitudes of each circle's samples (in-plane rotation).
#pragma once

#include <vector>

#include "util/image.h"

namespace sleight {

struct Circle {
  double cx = 0, cy = 0, radius = 0;  // pixels
};

// The smallest circle enclosing the mask, computed on its external contours'
// convex hull (engineering-facts.md: the same circle as from every pixel, far
// faster). Zero radius for an empty mask.
Circle CircumCircle(const Image8& mask);

struct FeatureOptions {
  int circles = 20;                 // concentric circles, radii k/circles of the circum-radius
  int points_on_innermost = 5;      // circle k has k times as many: 5 * (1 + ... + 20) = 1,050
  int canonical_radius_px = 32;     // the circum-circle is resampled to this radius
  double smoothing_width_px = 6.0;  // the paper's six-pixel Gaussian (full width at half maximum)
  void Check() const;               // OptionError naming the field
  int dimension() const;            // values per feature
};

// The feature of a grey image and its hand mask (same size). Empty if the mask is.
std::vector<float> InvariantFeature(const Image8& grey, const Image8& mask,
                                    const FeatureOptions& options = {});

}  // namespace sleight
