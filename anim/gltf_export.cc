#include "anim/gltf_export.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cctype>
#include <filesystem>
#include <functional>
#include <map>

#include "anim/export.h"
#include "render/skinning.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/json_file.h"

namespace sleight {
namespace fs = std::filesystem;
namespace {

aiMatrix4x4 Translation(const glm::dvec3& t) {
  aiMatrix4x4 m;
  aiMatrix4x4::Translation(aiVector3D(float(t.x), float(t.y), float(t.z)), m);
  return m;
}

aiQuaternion Quaternion(const glm::dmat3& r) {
  aiMatrix3x3 m;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) m[row][col] = float(r[col][row]);
  return aiQuaternion(m);
}

glm::dmat3 Rotation(const aiQuaternion& q) {
  const aiMatrix3x3 m = q.GetMatrix();
  glm::dmat3 r;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) r[col][row] = m[row][col];
  return r;
}

// The skeleton as nodes under `parent`: joint j's node at its rest offset.
aiNode* JointNodes(const BvhMotion& m, int joint, aiNode* parent) {
  aiNode* node = new aiNode(m.joints[joint].name);
  node->mParent = parent;
  node->mTransformation = Translation(m.joints[joint].offset / 100.0);
  std::vector<aiNode*> children;
  for (size_t c = 0; c < m.joints.size(); ++c)
    if (m.joints[c].parent == joint) children.push_back(JointNodes(m, int(c), node));
  node->addChildren(unsigned(children.size()), children.data());
  return node;
}

aiMesh* SkinnedMesh(const HandRig& rig, const HandShape& shape,
                    const UserProfile& profile) {
  // The mesh at rest, in the world-aligned frame the skeleton's rest uses.
  std::vector<SkinnedVertex> vertices;
  const PosedSkeleton rest = PoseSkeleton(rig, shape, HandPose{});
  SkinMesh(rig, rest, &vertices);
  aiMesh* mesh = new aiMesh;
  mesh->mName = "hand";
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mNumVertices = unsigned(vertices.size());
  mesh->mVertices = new aiVector3D[vertices.size()];
  mesh->mNormals = new aiVector3D[vertices.size()];
  mesh->mTextureCoords[0] = new aiVector3D[vertices.size()];
  mesh->mNumUVComponents[0] = 2;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const glm::vec3 p = vertices[i].position_in_world, n = vertices[i].normal_in_world;
    mesh->mVertices[i] = aiVector3D(p.x, p.y, p.z);
    mesh->mNormals[i] = aiVector3D(n.x, n.y, n.z);
    mesh->mTextureCoords[0][i] = aiVector3D(rig.uvs[i].x, 1 - rig.uvs[i].y, 0);
  }
  mesh->mNumFaces = unsigned(rig.num_triangles());
  mesh->mFaces = new aiFace[mesh->mNumFaces];
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    mesh->mFaces[f].mNumIndices = 3;
    mesh->mFaces[f].mIndices = new unsigned[3]{rig.indices[3 * f], rig.indices[3 * f + 1],
                                               rig.indices[3 * f + 2]};
  }
  // One bone a joint with weights; its offset takes a rest vertex into the
  // joint node's (translation-only) rest frame.
  std::map<int, std::vector<aiVertexWeight>> weights;
  for (size_t v = 0; v < rig.num_vertices(); ++v)
    for (int k = 0; k < 4; ++k)
      if (rig.weights[v][k] > 0)
        weights[rig.joint_ids[v][k]].push_back({unsigned(v), rig.weights[v][k]});
  mesh->mNumBones = unsigned(weights.size());
  mesh->mBones = new aiBone*[weights.size()];
  unsigned b = 0;
  for (auto& [joint, list] : weights) {
    aiBone* bone = new aiBone;
    bone->mName = JointName(joint);
    bone->mOffsetMatrix = Translation(-rest.joint_in_world(joint));
    bone->mNumWeights = unsigned(list.size());
    bone->mWeights = new aiVertexWeight[list.size()];
    std::copy(list.begin(), list.end(), bone->mWeights);
    mesh->mBones[b++] = bone;
  }
  (void)profile;
  return mesh;
}

// A glTF's "uri" is a URI reference: assimp writes the buffer's file name
// as it is, so "my hand.bin" would be an invalid URI. Percent-encode every
// byte outside RFC 3986's unreserved set (data: URIs are left alone).
std::string PercentEncoded(const std::string& name) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out += char(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

void PercentEncodeUris(const std::string& gltf_path) {
  Json gltf = ReadJsonFile(gltf_path);
  for (const char* list : {"buffers", "images"})
    if (gltf.contains(list) && gltf[list].is_array())
      for (Json& item : gltf[list])
        if (item.contains("uri") && item["uri"].is_string() &&
            item["uri"].get<std::string>().rfind("data:", 0) != 0)
          item["uri"] = PercentEncoded(item["uri"].get<std::string>());
  WriteJsonFile(gltf_path, gltf);
}

// The hand's material: the skin's mean colour.
aiMaterial* SkinMaterial(const UserProfile& profile) {
  aiMaterial* material = new aiMaterial;
  const aiColor4D skin(float(profile.skin.mean_rgb[0] / 255),
                       float(profile.skin.mean_rgb[1] / 255),
                       float(profile.skin.mean_rgb[2] / 255), 1);
  material->AddProperty(&skin, 1, AI_MATKEY_BASE_COLOR);
  material->AddProperty(&skin, 1, AI_MATKEY_COLOR_DIFFUSE);
  return material;
}

// Joint j's keys, one a frame: the root's position from the motion, the
// others' at their rest offsets; rotations from the BVH frame's channels.
aiNodeAnim* JointChannel(const BvhMotion& m, size_t j, size_t n) {
  aiNodeAnim* c = new aiNodeAnim;
  c->mNodeName = m.joints[j].name;
  c->mNumPositionKeys = unsigned(n);
  c->mPositionKeys = new aiVectorKey[n];
  c->mNumRotationKeys = unsigned(n);
  c->mRotationKeys = new aiQuatKey[n];
  c->mNumScalingKeys = 1;
  c->mScalingKeys = new aiVectorKey[1]{aiVectorKey(0, aiVector3D(1, 1, 1))};
  const size_t first =
      j == 0 ? 3 : 6 + 3 * (j - 1);  // the joint's rotation channels in a BVH frame
  for (size_t f = 0; f < n; ++f) {
    const auto& v = m.frames[f];
    const glm::dvec3 position =
        j == 0 ? glm::dvec3(v[0], v[1], v[2]) / 100.0 : m.joints[j].offset / 100.0;
    c->mPositionKeys[f] = aiVectorKey(
        double(f), aiVector3D(float(position.x), float(position.y), float(position.z)));
    c->mRotationKeys[f] = aiQuatKey(
        double(f), Quaternion(RotationZxyDeg(v[first], v[first + 1], v[first + 2])));
  }
  return c;
}

// The motion as an animation of `frames` keys, one channel a joint.
aiAnimation* TrackAnimation(const BvhMotion& m, size_t frames, double fps) {
  aiAnimation* animation = new aiAnimation;
  animation->mName = "track";
  animation->mTicksPerSecond = fps;
  animation->mDuration = double(frames - 1);
  animation->mNumChannels = unsigned(m.joints.size());
  animation->mChannels = new aiNodeAnim*[m.joints.size()];
  for (size_t j = 0; j < m.joints.size(); ++j)
    animation->mChannels[j] = JointChannel(m, j, frames);
  return animation;
}

// Writes the scene with assimp's exporter `format`. assimp writes a .gltf's
// buffer beside it under the same stem: write both in a temporary folder
// and move them into place.
void ExportSceneInPlace(const aiScene& scene, const std::string& path, const char* format,
                        const std::string& format_name) {
  const std::string ext = fs::path(path).extension().string();
  const fs::path target(path);
  RemoveStaleTemporariesOf(path);  // a killed export's folder
  const fs::path tmp_dir = fs::path(TemporaryPathFor(path) + ".d");
  std::error_code ec;
  fs::create_directories(tmp_dir, ec);
  if (ec) throw FileError(path, "cannot write beside it: " + ec.message());
  const fs::path tmp = tmp_dir / target.filename();
  Assimp::Exporter exporter;
  const aiReturn r = exporter.Export(&scene, format, tmp.string());
  if (r != AI_SUCCESS) {
    fs::remove_all(tmp_dir, ec);
    throw FileError(
        path, "assimp could not write " + format_name + ": " + exporter.GetErrorString());
  }
  if (ext == ".gltf") PercentEncodeUris(tmp.string());
  for (const auto& entry : fs::directory_iterator(tmp_dir)) {
    fs::rename(entry.path(),
               (target.parent_path().empty() ? fs::path(".") : target.parent_path()) /
                   entry.path().filename(),
               ec);
    if (ec) break;
  }
  fs::remove_all(tmp_dir);
  if (ec) throw FileError(path, "cannot move the export into place: " + ec.message());
}

// The skinned hand and its animation as one scene, written by assimp's
// exporter `format` ("gltf2", "glb2", "fbxa").
void ExportAnimatedHand(const std::string& path, const char* format,
                        const std::string& format_name, const HandRig& rig,
                        const UserProfile& profile, const std::vector<HandPose>& poses,
                        double fps) {
  const BvhMotion m = MakeBvh(rig, profile.shape, poses, fps);
  aiScene scene;
  scene.mRootNode = new aiNode("scene");
  aiNode* skeleton = JointNodes(m, 0, scene.mRootNode);
  aiNode* mesh_node = new aiNode("hand-mesh");
  mesh_node->mParent = scene.mRootNode;
  mesh_node->mNumMeshes = 1;
  mesh_node->mMeshes = new unsigned[1]{0};
  aiNode* top[] = {skeleton, mesh_node};
  scene.mRootNode->addChildren(2, top);
  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh* [1] { SkinnedMesh(rig, profile.shape, profile) };
  scene.mMeshes[0]->mMaterialIndex = 0;
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { SkinMaterial(profile) };
  scene.mNumAnimations = 1;
  scene.mAnimations = new aiAnimation* [1] { TrackAnimation(m, poses.size(), fps) };
  ExportSceneInPlace(scene, path, format, format_name);
}
}  // namespace

void WriteGltf(const std::string& path, const HandRig& rig, const UserProfile& profile,
               const std::vector<HandPose>& poses, double fps) {
  const std::string ext = fs::path(path).extension().string();
  if (ext != ".gltf" && ext != ".glb")
    throw OptionError("path", "the file must end in .gltf or .glb");
  if (poses.empty()) throw OptionError("path", "no frames");
  ExportAnimatedHand(path, ext == ".glb" ? "glb2" : "gltf2", "glTF", rig, profile, poses,
                     fps);
}

void WriteFbx(const std::string& path, const HandRig& rig, const UserProfile& profile,
              const std::vector<HandPose>& poses, double fps) {
  if (fs::path(path).extension() != ".fbx")
    throw OptionError("path", "the file must end in .fbx");
  if (poses.empty()) throw OptionError("path", "no frames");
  ExportAnimatedHand(path, "fbxa", "FBX", rig, profile, poses, fps);
}

std::vector<HandPose> PosesFromGltf(const std::string& path, const HandRig& rig,
                                    const HandShape& shape, int* frames_in_file,
                                    int* joints_in_file) {
  Assimp::Importer importer;
  // FBX: the joints as the nodes they are, without assimp's pivot helpers.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr)
    throw FileError(path,
                    std::string("assimp cannot read it: ") + importer.GetErrorString());
  if (scene->mNumAnimations != 1)
    throw FileError(path, "not a Sleight export (expected one animation)");
  const aiAnimation* a = scene->mAnimations[0];
  std::map<std::string, const aiNodeAnim*> channels;
  for (unsigned c = 0; c < a->mNumChannels; ++c)
    channels[a->mChannels[c]->mNodeName.C_Str()] = a->mChannels[c];
  if (joints_in_file) *joints_in_file = int(channels.size());
  // The same skeleton as a BVH motion, then the BVH path back to poses.
  BvhMotion m = MakeBvh(rig, shape, {}, a->mTicksPerSecond > 0 ? a->mTicksPerSecond : 30);
  const aiNodeAnim* root =
      channels.count(m.joints[0].name) ? channels[m.joints[0].name] : nullptr;
  if (root == nullptr) throw FileError(path, "not a Sleight export (no wrist channel)");
  const unsigned frames = root->mNumRotationKeys;
  if (frames_in_file) *frames_in_file = int(frames);
  for (unsigned f = 0; f < frames; ++f) {
    std::vector<double> values;
    for (const BvhJoint& joint : m.joints) {
      const auto it = channels.find(joint.name);
      if (it == channels.end() || it->second->mNumRotationKeys != frames ||
          it->second->mNumPositionKeys < 1)
        throw FileError(path, "not a Sleight export (joint '" + joint.name + "')");
      if (joint.parent < 0) {
        if (it->second->mNumPositionKeys != frames)
          throw FileError(path, "not a Sleight export (wrist keys)");
        const aiVector3D p = it->second->mPositionKeys[f].mValue;
        values.insert(values.end(), {100.0 * p.x, 100.0 * p.y, 100.0 * p.z});
      }
      const glm::dvec3 zxy = EulerZxyDeg(Rotation(it->second->mRotationKeys[f].mValue));
      values.insert(values.end(), {zxy.x, zxy.y, zxy.z});
    }
    m.frames.push_back(values);
  }
  return PosesFromBvh(rig, shape, m, path);
}

}  // namespace sleight
