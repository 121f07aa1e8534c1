// A silhouette rasteriser on the CPU, for mask-only renders (issue #17,
// item 4). Measured on llvmpipe at 128x128, the per-draw and per-readback
// costs are small (about 15 us of 340 on a loaded machine, and tiling 64
// hands into one framebuffer saved none of it); the cost is per triangle,
// and rasterising the hand's 2,314 triangles here is several times cheaper
// than llvmpipe's vertex, setup and binning pipeline.
//
// It follows OpenGL's rules as llvmpipe implements them: the viewport
// transform in float, vertices snapped to 1/256 pixel, pixel centres at
// half-integers, a pixel covered when its centre is inside a triangle (a
// top-left rule on edges, so that a pixel on an edge two triangles share is
// covered once), faces clockwise in window coordinates in front (the
// camera's projection flips the image, renderer.cc). Masks agree with
// llvmpipe's up to pixels whose centre lies within rounding of an edge
// (renderer_test.cc bounds the difference).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "util/image.h"

namespace sleight {

// Rasterises the triangles `indices` (three per triangle) of the vertices
// `positions_in_clip` (OpenGL clip coordinates) into `mask`, which must be
// width x height, one channel, cleared by the caller: covered pixels become
// 255, row 0 is the window's row 0. Back faces (counter-clockwise in window
// coordinates) are skipped when `cull_back_faces`.
//
// Returns false, with the mask untouched, if any vertex lies outside the
// near and far planes or far outside the image (OpenGL would clip its
// triangles; the caller renders those with OpenGL instead).
bool RasterizeSilhouette(const std::vector<glm::vec4>& positions_in_clip,
                         const std::vector<uint32_t>& indices, bool cull_back_faces,
                         Image8* mask);

}  // namespace sleight
