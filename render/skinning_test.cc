#include "render/skinning.h"

#include <gtest/gtest.h>

#include "models/rig_loader.h"

namespace sleight {
namespace {

TEST(Skinning, RestPoseReproducesTheBindMesh) {
  for (Side side : {Side::kLeft, Side::kRight}) {
    const HandRig rig = LoadDefaultRig(side);
    std::vector<SkinnedVertex> skinned;
    SkinMesh(rig, PoseSkeleton(rig, {}, {}), &skinned);
    ASSERT_EQ(skinned.size(), rig.num_vertices());
    const glm::dmat4 hand_from_model = glm::inverse(rig.model_from_hand);
    for (size_t v = 0; v < skinned.size(); ++v) {
      const glm::dvec3 expected(hand_from_model *
                                glm::dvec4(glm::dvec3(rig.positions[v]), 1));
      EXPECT_LT(glm::length(glm::dvec3(skinned[v].position_in_world) - expected), 1e-6);
      const glm::dvec3 normal = glm::dmat3(hand_from_model) * glm::dvec3(rig.normals[v]);
      EXPECT_GT(glm::dot(glm::dvec3(skinned[v].normal_in_world), normal), 0.9999);
    }
  }
}

TEST(Skinning, BendingAFingerMovesOnlyItsSkin) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  HandPose bent;
  bent.angle(kMiddlePipFlex) = 80;
  std::vector<SkinnedVertex> rest, posed;
  SkinMesh(rig, PoseSkeleton(rig, {}, {}), &rest);
  SkinMesh(rig, PoseSkeleton(rig, {}, bent), &posed);
  int moved_middle = 0;
  for (size_t v = 0; v < rest.size(); ++v) {
    const float moved =
        glm::length(posed[v].position_in_world - rest[v].position_in_world);
    const int part = rig.vertex_parts[v];
    if (part == PartOfJoint(kMiddleDistal)) moved_middle += moved > 0.005f;
    if (part == 1 || part == PartOfJoint(kIndexDistal) ||
        part == PartOfJoint(kRingDistal)) {
      EXPECT_LT(moved, 1e-6f);
    }
    EXPECT_NEAR(glm::length(posed[v].normal_in_world), 1.0f, 1e-4f);
  }
  EXPECT_GT(moved_middle, 20);
}

TEST(Skinning, ShapeScalesTheMeshWithTheBones) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  HandShape big;
  big.scale = 1.2;
  std::vector<SkinnedVertex> rest, scaled;
  SkinMesh(rig, PoseSkeleton(rig, {}, {}), &rest);
  SkinMesh(rig, PoseSkeleton(rig, big, {}), &scaled);
  for (size_t v = 0; v < rest.size(); ++v)
    EXPECT_LT(glm::length(scaled[v].position_in_world - 1.2f * rest[v].position_in_world),
              1e-5f);

  HandShape thick;
  thick.thickness = 1.3;  // the palm gets deeper along the hand frame's Z
  SkinMesh(rig, PoseSkeleton(rig, thick, {}), &scaled);
  float rest_depth = 0, thick_depth = 0;
  for (size_t v = 0; v < rest.size(); ++v) {
    if (rig.vertex_parts[v] != 1) continue;
    rest_depth = std::max(rest_depth, std::abs(rest[v].position_in_world.z));
    thick_depth = std::max(thick_depth, std::abs(scaled[v].position_in_world.z));
  }
  EXPECT_NEAR(thick_depth / rest_depth, 1.3f, 0.02f);
}

}  // namespace
}  // namespace sleight
