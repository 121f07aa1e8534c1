#include "models/rig_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <unordered_map>

#include "util/assets.h"
#include "util/error.h"
#include "util/json_file.h"

namespace sleight {
namespace {

constexpr int kMappingVersion = 1;

glm::dmat4 ToGlm(const aiMatrix4x4& m) {
  // assimp is row-major (m.a4 is the x translation); GLM is column-major.
  return glm::dmat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3,
                    m.d3, m.a4, m.b4, m.c4, m.d4);
}

struct NodeInfo {
  glm::dmat4 model_from_node;
  std::string parent;
};

void CollectNodes(const aiNode* node, const glm::dmat4& model_from_parent,
                  const std::string& parent,
                  std::unordered_map<std::string, NodeInfo>* nodes) {
  const glm::dmat4 model_from_node = model_from_parent * ToGlm(node->mTransformation);
  (*nodes)[node->mName.C_Str()] = {model_from_node, parent};
  for (unsigned i = 0; i < node->mNumChildren; ++i)
    CollectNodes(node->mChildren[i], model_from_node, node->mName.C_Str(), nodes);
}

struct Influence {
  int joint;
  float weight;
};

}  // namespace

RigMapping ReadRigMapping(const std::string& path) {
  const Json json = ReadJsonFile(path);
  return RigMappingFromJson(JsonView(json, path));
}

RigMapping RigMappingFromJson(const JsonView& root) {
  root.CheckFormat("sleight-rig-mapping", kMappingVersion);
  root.RejectUnknownKeys(
      {"format", "version", "side", "metres_per_unit", "joints", "notes"});
  RigMapping mapping;
  mapping.source = root.file();
  if (auto side = root.Find("side")) {
    const std::string text = side->String();
    if (text != "left" && text != "right") side->Fail("expected \"left\" or \"right\"");
    mapping.side = ParseSide(text);
  }
  if (auto scale = root.Find("metres_per_unit"))
    mapping.metres_per_unit = scale->NumberIn(1e-6, 1e3);
  for (const auto& [ours, theirs] : root.At("joints").Items()) {
    const int joint = JointByName(ours);
    if (joint < 0)
      theirs.Fail("unknown joint (our joints are named as in WebXR, e.g. wrist)");
    const std::string node = theirs.String();
    for (const auto& [other, other_node] : mapping.node_by_joint)
      if (other_node == node)
        theirs.Fail("node '" + node + "' is already mapped to " + JointName(other));
    mapping.node_by_joint[joint] = node;
  }
  return mapping;
}

namespace {

// The nodes' names both ways: the node of each of our joints, and the joint
// of each mapped node.
struct JointNodes {
  std::array<std::string, kNumJoints> node_of_joint;
  std::unordered_map<std::string, int> joint_of_node;
};

// The scene from the file, or FileError.
const aiScene* ImportScene(const std::string& path, Assimp::Importer* importer) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw FileError(path, "no such rig file");
  const aiScene* scene = importer->ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                aiProcess_GenSmoothNormals | aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode)
    throw FileError(
        path, std::string("not a readable rig (") + importer->GetErrorString() + ")");
  return scene;
}

// Finds the first node (depth first) holding a skinned mesh and sets
// `mesh_from_scene` from its transform; false if there is none below `node`.
bool FindSkinnedMeshNode(const aiScene* scene, const aiNode* node,
                         const glm::dmat4& scene_from_parent,
                         glm::dmat4* mesh_from_scene) {
  const glm::dmat4 scene_from_node = scene_from_parent * ToGlm(node->mTransformation);
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    if (scene->mMeshes[node->mMeshes[i]]->mNumBones > 0) {
      *mesh_from_scene = glm::inverse(scene_from_node);
      return true;
    }
  }
  for (unsigned i = 0; i < node->mNumChildren; ++i)
    if (FindSkinnedMeshNode(scene, node->mChildren[i], scene_from_node, mesh_from_scene))
      return true;
  return false;
}

// Every joint's node (by the mapping, else by our name), and the joint
// positions from the nodes, brought into the skinned mesh's space.
JointNodes MapJointNodes(const std::unordered_map<std::string, NodeInfo>& nodes,
                         const RigMapping& mapping, const std::string& path,
                         const glm::dmat4& mesh_from_scene, HandRig* rig) {
  JointNodes map;
  for (int j = 0; j < kNumJoints; ++j) {
    auto it = mapping.node_by_joint.find(j);
    map.node_of_joint[j] = it != mapping.node_by_joint.end() ? it->second : JointName(j);
    if (!nodes.count(map.node_of_joint[j])) {
      if (it != mapping.node_by_joint.end())
        throw FileError(mapping.source, "key 'joints." + std::string(JointName(j)) +
                                            "': " + path + " has no node '" +
                                            map.node_of_joint[j] + "'");
      throw FileError(path, "the rig has no joint '" + map.node_of_joint[j] +
                                "' (for our " + JointName(j) +
                                "); map its names with --rig-mapping");
    }
    map.joint_of_node[map.node_of_joint[j]] = j;
    rig->joint_in_model[j] =
        glm::dvec3(mesh_from_scene * nodes.at(map.node_of_joint[j]).model_from_node[3]) *
        mapping.metres_per_unit;
  }
  return map;
}

// The joint a bone's weights go to: its own if mapped, else its nearest
// mapped ancestor's (the wrist if none).
int JointForBone(std::string name, const JointNodes& map,
                 const std::unordered_map<std::string, NodeInfo>& nodes) {
  for (int guard = 0; guard < 1000 && !name.empty(); ++guard) {
    if (auto it = map.joint_of_node.find(name); it != map.joint_of_node.end())
      return it->second;
    auto node = nodes.find(name);
    if (node == nodes.end()) break;
    name = node->second.parent;
  }
  return int(kWrist);
}

// Each vertex's influences from the mesh's bones; a mapped bone's bind pose
// sets its joint's position.
std::vector<std::vector<Influence>> BoneInfluences(
    const aiMesh* mesh, const JointNodes& map,
    const std::unordered_map<std::string, NodeInfo>& nodes, double unit,
    const std::string& path, HandRig* rig) {
  std::vector<std::vector<Influence>> influences(mesh->mNumVertices);
  for (unsigned b = 0; b < mesh->mNumBones; ++b) {
    const aiBone* bone = mesh->mBones[b];
    const int joint = JointForBone(bone->mName.C_Str(), map, nodes);
    if (map.joint_of_node.count(bone->mName.C_Str())) {
      // The bind pose: inverse of the bone's offset matrix (mesh from bone).
      const glm::dmat4 mesh_from_bone = glm::inverse(ToGlm(bone->mOffsetMatrix));
      rig->joint_in_model[joint] = glm::dvec3(mesh_from_bone[3]) * unit;
    }
    for (unsigned w = 0; w < bone->mNumWeights; ++w) {
      const aiVertexWeight& vw = bone->mWeights[w];
      if (vw.mVertexId >= mesh->mNumVertices)
        throw FileError(path, "skin weight on a missing vertex");
      if (vw.mWeight > 0) influences[vw.mVertexId].push_back({joint, vw.mWeight});
    }
  }
  return influences;
}

// One vertex's influences merged per joint, the four largest kept and
// renormalised, appended to the rig; FileError if it has none.
void AppendSkinWeights(const std::vector<Influence>& influences, unsigned v,
                       const aiMesh* mesh, const std::string& path, HandRig* rig) {
  std::vector<Influence> merged;
  for (const Influence& in : influences) {
    auto it = std::find_if(merged.begin(), merged.end(),
                           [&](const Influence& x) { return x.joint == in.joint; });
    if (it == merged.end())
      merged.push_back(in);
    else
      it->weight += in.weight;
  }
  std::sort(merged.begin(), merged.end(),
            [](const Influence& a, const Influence& b) { return a.weight > b.weight; });
  if (merged.empty())
    throw FileError(path, "vertex " + std::to_string(v) + " of mesh '" +
                              mesh->mName.C_Str() + "' has no skin weights");
  merged.resize(std::min<size_t>(merged.size(), 4));
  float total = 0;
  for (const Influence& in : merged) total += in.weight;
  std::array<uint8_t, 4> ids{};
  glm::vec4 weights(0.0f);
  for (size_t k = 0; k < merged.size(); ++k) {
    ids[k] = uint8_t(merged[k].joint);
    weights[k] = merged[k].weight / total;
  }
  rig->joint_ids.push_back(ids);
  rig->weights.push_back(weights);
}

// A skinned mesh's vertices (position, normal, uv, skin weights) and
// triangles, appended to the rig's.
void AppendSkinnedMesh(const aiMesh* mesh, const JointNodes& map,
                       const std::unordered_map<std::string, NodeInfo>& nodes,
                       double unit, const std::string& path, HandRig* rig) {
  const uint32_t base = uint32_t(rig->positions.size());
  const std::vector<std::vector<Influence>> influences =
      BoneInfluences(mesh, map, nodes, unit, path, rig);
  for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
    const aiVector3D& pos = mesh->mVertices[v];
    rig->positions.emplace_back(pos.x * unit, pos.y * unit, pos.z * unit);
    const aiVector3D n = mesh->HasNormals() ? mesh->mNormals[v] : aiVector3D(0, 1, 0);
    rig->normals.push_back(glm::normalize(glm::vec3(n.x, n.y, n.z)));
    const aiVector3D uv =
        mesh->HasTextureCoords(0) ? mesh->mTextureCoords[0][v] : aiVector3D();
    rig->uvs.emplace_back(uv.x, 1.0f - uv.y);  // assimp flips glTF's v; flip it back
    AppendSkinWeights(influences[v], v, mesh, path, rig);
  }
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    const aiFace& face = mesh->mFaces[f];
    if (face.mNumIndices != 3) continue;
    for (int k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= mesh->mNumVertices)
        throw FileError(path, "face index out of range");
      rig->indices.push_back(base + face.mIndices[k]);
    }
  }
}

}  // namespace

HandRig LoadHandRig(const std::string& path, Side side, const RigMapping& mapping) {
  Assimp::Importer importer;
  const aiScene* scene = ImportScene(path, &importer);

  HandRig rig;
  rig.side = mapping.side.value_or(side);
  rig.source = path;
  const double unit = mapping.metres_per_unit;

  std::unordered_map<std::string, NodeInfo> nodes;
  CollectNodes(scene->mRootNode, glm::dmat4(1.0), "", &nodes);
  // Skin vertices and bind matrices live in the skinned mesh's space; joints
  // known only as nodes are brought there from the scene.
  glm::dmat4 mesh_from_scene(1.0);
  FindSkinnedMeshNode(scene, scene->mRootNode, glm::dmat4(1.0), &mesh_from_scene);
  const JointNodes map = MapJointNodes(nodes, mapping, path, mesh_from_scene, &rig);

  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (mesh->mNumBones == 0 || !(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE))
      continue;
    AppendSkinnedMesh(mesh, map, nodes, unit, path, &rig);
  }
  if (rig.indices.empty()) throw FileError(path, "the rig has no skinned triangle mesh");
  BuildSkeletonFrames(&rig);
  return rig;
}

std::string DefaultRigPath(Side side) {
  return AssetPath(std::string("rig/") + SideName(side) + ".glb");
}

HandRig LoadDefaultRig(Side side) { return LoadHandRig(DefaultRigPath(side), side); }

HandRig LoadRigFromOptions(const std::string& rig_path, const std::string& mapping_path,
                           Side side) {
  RigMapping mapping;
  if (!mapping_path.empty()) mapping = ReadRigMapping(mapping_path);
  if (rig_path.empty()) {
    if (!mapping_path.empty()) throw OptionError::Needs("mapping_path", "rig_path");
    return LoadDefaultRig(side);
  }
  return LoadHandRig(rig_path, side, mapping);
}

}  // namespace sleight
