#include "render/skinning.h"

namespace sleight {

void SkinMesh(const HandRig& rig, const PosedSkeleton& skeleton, std::vector<SkinnedVertex>* out) {
  const size_t n = rig.num_vertices();
  out->resize(n);
  const glm::mat4* bind = skeleton.world_from_bind.data();
  for (size_t v = 0; v < n; ++v) {
    const auto& ids = rig.joint_ids[v];
    const glm::vec4& w = rig.weights[v];
    glm::mat4 m = w[0] * bind[ids[0]];
    for (int k = 1; k < 4; ++k)
      if (w[k] > 0) m += w[k] * bind[ids[k]];
    const glm::vec3 c0(m[0]), c1(m[1]), c2(m[2]);
    const glm::vec3& p = rig.positions[v];
    const glm::vec3& nrm = rig.normals[v];
    SkinnedVertex& s = (*out)[v];
    s.position_in_world = c0 * p.x + c1 * p.y + c2 * p.z + glm::vec3(m[3]);
    // cofactor(M) = det(M) * inverse(M)^T, columns c1 x c2, c2 x c0, c0 x c1.
    const glm::vec3 normal = glm::cross(c1, c2) * nrm.x + glm::cross(c2, c0) * nrm.y +
                             glm::cross(c0, c1) * nrm.z;
    const float len = glm::length(normal);
    s.normal_in_world = len > 0 ? normal / len : nrm;
  }
}

}  // namespace sleight
