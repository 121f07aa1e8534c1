// The hand rig: a skinned mesh and its 25-joint skeleton as plain data.
//
// Frames: "model" is the rig file's own space (metres). Each joint has an
// anatomical frame built from the joint positions, not from the file's node
// orientations, so that any rig with the same joints behaves the same: local
// -Z points along the bone toward the next joint, +Y to the back of the hand
// (for the thumb, to its nail), +X = Y x Z. The "hand" frame has its origin
// at the wrist, +Y toward the middle finger's knuckle, +Z out of the palm
// (the way the palm faces), +X = Y x Z.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "models/joints.h"

namespace sleight {

enum class Side { kLeft, kRight };
const char* SideName(Side side);          // "left", "right"
Side ParseSide(const std::string& text);  // throws OptionError on anything else

struct HandRig {
  Side side = Side::kRight;
  std::string source;  // the file it was loaded from

  // Bind mesh in model space; triangles wind counter-clockwise seen from outside.
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;     // texture coordinates, v = 0 at the image's top row
  std::vector<uint32_t> indices;  // three per triangle
  // Up to four skin influences per vertex; weights sum to 1.
  std::vector<std::array<uint8_t, 4>> joint_ids;
  std::vector<glm::vec4> weights;
  std::vector<uint8_t> vertex_parts;  // part label (joints.h) of the dominant joint

  // Skeleton at rest, in model space.
  std::array<glm::dvec3, kNumJoints> joint_in_model{};
  std::array<glm::dmat3, kNumJoints> model_from_joint_rotation{};  // anatomical frames
  // Rotation axes in each joint's local frame, signed so that a positive
  // rotation is a positive DoF value (joints.h). Zero where a joint has none.
  std::array<glm::dvec3, kNumJoints> flex_axis{};
  std::array<glm::dvec3, kNumJoints> abduction_axis{};
  glm::dmat4 model_from_hand{1.0};
  // Per finger (Finger order), how far the mesh reaches beyond the distal
  // joint along the distal bone, as a multiple of that joint's distance to
  // the tip joint: the rig's tip joint lies inside the finger's pad (about
  // half way for the default rig, 1.7-2.0 here), while the fingertip
  // landmark (MediaPipe's) is at the end of the finger. 1: at the joint.
  std::array<double, kNumFingers> fingertip_reach{1, 1, 1, 1, 1};

  size_t num_vertices() const { return positions.size(); }
  size_t num_triangles() const { return indices.size() / 3; }
};

// Derives the anatomical frames, rotation axes, hand frame and vertex parts
// from joint_in_model, the side and the skin weights. Throws FileError (on
// rig.source) if the geometry is degenerate or contradicts the side.
void BuildSkeletonFrames(HandRig* rig);

}  // namespace sleight
