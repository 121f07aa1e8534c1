// The user's skin texture: the photo projected onto the fitted mesh through
// the rig's UVs (paper, section 8: "map the texture from the real hand onto
// the rendered one"). Texels the photo does not see take the mean skin colour.
#pragma once

#include <glm/glm.hpp>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "render/camera.h"
#include "util/image.h"

namespace sleight {

struct TextureOptions {
  int size = 512;  // texture width and height, pixels
  double depth_tolerance_m =
      0.004;                // a texel is seen if within this of the visible surface
  double min_facing = 0.2;  // cosine between the normal and the view ray
  // A photo pixel darker than this fraction of the hand's median brightness
  // is not skin the fit put a finger on but the background or a shadow
  // between the fingers, which the mask let in (a texel there takes the
  // mean skin colour instead). 0: every pixel inside the mask.
  double min_relative_brightness = 0.5;
  void Check() const;
};

struct ProjectedTexture {
  Image8 rgb;           // size x size, RGB
  double coverage = 0;  // fraction of the mesh's texels the photo saw
};

// `photo` is RGB, `photo_mask` the hand's mask (255) at the same size, and
// `camera` the photo's camera at that size.
ProjectedTexture ProjectTexture(const HandRig& rig, const HandShape& shape,
                                const HandPose& pose, const Camera& camera,
                                const Image8& photo, const Image8& photo_mask,
                                const glm::dvec3& fill_rgb,
                                const TextureOptions& options = {});

}  // namespace sleight
