// Variants of one labelled photo's hand: what lets a handful of real photos
// (the paper's conclusion, section 8: real images and renderings together)
// stand for the ways the same letter looks another time. Each variant turns
// the hand a little in the image plane, foreshortens it as a small turn
// about the vertical would, changes its contrast, lighting and sharpness, and moves
// the mask's edge by a pixel or two, as another segmentation would.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "util/image.h"

namespace sleight {

// Variants of each photo when a few photos a letter enrol a user beside a
// rendered database (`train DB --images`, `eval letters --protocol
// enrolled`): chosen on hand1's enrolled protocol, 400 against 200 and 100
// (README, "Letters on real photos").
constexpr int kEnrolmentVariants = 400;
// The fraction of those variants whose mask has its enclosed holes filled
// (AugmentOptions::fill_holes): chosen on hand1's enrolled protocol (README).
constexpr double kEnrolmentFillHoles = 0.5;

struct AugmentOptions {
  int variants = 40;     // per photo (the photo itself is not among them)
  double roll_deg = 12;  // in-plane rotation within +- this
  double squash = 0.15;  // width times 1 - U(0, squash): a small turn
  double gain = 0.25;    // grey levels times 1 +- U(0, gain)
  double gamma = 0.3;    // and raised to exp(+- U(0, gamma))
  // Light from one side: grey levels times 1 + g t, t from -1 to 1 across
  // the hand in a random direction, g in U(0, gradient).
  double gradient = 0;
  double blur_sigma_max = 1.2;  // Gaussian blur, pixels
  double noise_sigma_max = 5;   // camera noise, grey levels
  int mask_edge_px = 2;         // the mask eroded or dilated by up to this
  // The fraction of variants whose mask has its enclosed holes filled. A
  // shadowed crease can leave a hole in one photo's skin mask that the same
  // letter in other light does not have (hand1's n enrolled in diffuse
  // light), and a photo that stands for its letter must cover both.
  double fill_holes = 0;
  uint64_t seed = 1;
  void Check() const;  // OptionError naming the field
};

struct GreyAndMask {
  Image8 grey, mask;  // one size, one channel; mask 255 on the hand
};

// `variants` variants of the hand in (grey, mask), less any whose mask
// came out empty; deterministic in the seed. The images may be of any size; each variant
// is as large as needed to hold the turned hand.
std::vector<GreyAndMask> AugmentHand(const Image8& grey, const Image8& mask,
                                     const AugmentOptions& options = {});

// Variant `index` of those alone (the same image as AugmentHand's, when
// none before it was left empty), for making them one at a time on several
// threads; false if nothing of the mask is left. `variants` is not read.
bool AugmentVariant(const Image8& grey, const Image8& mask, const AugmentOptions& options,
                    int index, GreyAndMask* out);

}  // namespace sleight
