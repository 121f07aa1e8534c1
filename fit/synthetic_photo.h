// Photos of a known hand, made by the renderer: the fitter's ground truth
// (COLMAP's scene/synthetic.h habit: the generator is an API tests use too).
#pragma once

#include <glm/glm.hpp>
#include <memory>

#include "fit/hand_fitter.h"
#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "util/image.h"

namespace sleight {

// A skin-like RGB texture: the base colour with blotches and fine grain.
Image8 MakeSkinTexture(int size, const glm::dvec3& base_rgb, unsigned seed);

struct SyntheticPhotoOptions {
  int width = 320, height = 320;
  double scale_range = 0.15;          // shape scale uniform in 1 +- this
  double finger_length_range = 0.10;  // each finger's length in 1 +- this
  double translation_m = 0.03;        // wrist x and y within +- this
  double roll_deg = 15, yaw_deg = 20, pitch_deg = 10;  // wrist turns within +- these
  double noise_sigma = 4.0;                            // camera noise, grey levels
  glm::dvec3 background_rgb{0.55, 0.58, 0.60};         // a neutral wall
  void Check() const;
};

struct SyntheticPhoto {
  Image8 rgb;   // the photo
  Image8 mask;  // the true silhouette
  HandShape shape;
  HandPose pose;
};

// The configuration is kept; shape and wrist are drawn from `seed`.
SyntheticPhoto MakeSyntheticPhoto(const HandRig& rig, const HandPose& configuration,
                                  const PhotoCamera& camera,
                                  const SyntheticPhotoOptions& options, unsigned seed);

// A drawn face (oval of `skin_rgb` with hair, brows, eyes, nose and mouth)
// `height` pixels tall about (cx, cy), painted into an RGB image: what the
// face detector must find and the skin detector takes for skin. Tests put
// it beside a rendered hand, as a person filming themselves has it.
void DrawFace(Image8* rgb, double cx, double cy, double height,
              const glm::dvec3& skin_rgb);

// A 1000x400 photo: a rendered open hand (seed's shape, nearly centred)
// and at the left a drawn face of the hand's mean colour, larger than the
// hand and not touching it. `mask` is the hand's alone.
SyntheticPhoto MakeHandBesideAFace(const HandRig& rig, unsigned seed);

}  // namespace sleight
