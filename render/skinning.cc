#include "render/skinning.h"

#include <array>
#include <cmath>

namespace sleight {
namespace {

// An affine transform's top three rows, column-major: columns c0, c1, c2, t.
using Affine = std::array<float, 12>;

Affine ToAffine(const glm::mat4& m) {
  Affine a;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) a[3 * c + r] = m[c][r];
  return a;
}

glm::vec3 Column(const Affine& a, int c) {
  return {a[3 * c], a[3 * c + 1], a[3 * c + 2]};
}

}  // namespace

void SkinMesh(const HandRig& rig, const PosedSkeleton& skeleton,
              std::vector<SkinnedVertex>* out, bool with_normals) {
  const size_t n = rig.num_vertices();
  out->resize(n);
  std::array<Affine, kNumJoints> bind;
  for (int j = 0; j < kNumJoints; ++j) bind[j] = ToAffine(skeleton.world_from_bind[j]);
  for (size_t v = 0; v < n; ++v) {
    const auto& ids = rig.joint_ids[v];
    const glm::vec4& w = rig.weights[v];
    Affine m;
    const Affine& first = bind[ids[0]];
    for (int k = 0; k < 12; ++k) m[k] = w[0] * first[k];
    for (int i = 1; i < 4; ++i) {
      if (w[i] == 0) continue;
      const Affine& b = bind[ids[i]];
      for (int k = 0; k < 12; ++k) m[k] += w[i] * b[k];
    }
    const glm::vec3 c0 = Column(m, 0), c1 = Column(m, 1), c2 = Column(m, 2);
    const glm::vec3& p = rig.positions[v];
    SkinnedVertex& s = (*out)[v];
    s.position_in_world = c0 * p.x + c1 * p.y + c2 * p.z + Column(m, 3);
    if (!with_normals) continue;
    const glm::vec3& nrm = rig.normals[v];
    // cofactor(M) = det(M) * inverse(M)^T, columns c1 x c2, c2 x c0, c0 x c1:
    // the right normal transform under the shape's non-uniform scaling.
    const glm::vec3 normal = glm::cross(c1, c2) * nrm.x + glm::cross(c2, c0) * nrm.y +
                             glm::cross(c0, c1) * nrm.z;
    const float squared = glm::dot(normal, normal);
    s.normal_in_world = squared > 0 ? normal * (1.0f / std::sqrt(squared)) : nrm;
  }
}

}  // namespace sleight
