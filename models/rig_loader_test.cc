#include "models/rig_loader.h"

#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <fstream>
#include <functional>

#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/json_file.h"

namespace sleight {
namespace {

using testing::ErrorOf;

TEST(RigLoader, DefaultRigHasTheWebXrSkeletonAndSkin) {
  for (Side side : {Side::kLeft, Side::kRight}) {
    const HandRig rig = LoadDefaultRig(side);
    EXPECT_EQ(rig.side, side);
    EXPECT_EQ(rig.joint_in_model.size(), 25u);
    EXPECT_EQ(rig.num_vertices(), 1360u);
    EXPECT_EQ(rig.num_triangles(), 2314u);
    ASSERT_EQ(rig.weights.size(), rig.num_vertices());
    for (size_t v = 0; v < rig.num_vertices(); ++v) {
      const glm::vec4& w = rig.weights[v];
      EXPECT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-5f);
      for (int k = 0; k < 4; ++k) {
        EXPECT_GE(w[k], 0.0f);
        EXPECT_LT(rig.joint_ids[v][k], kNumJoints);
      }
    }
    // Wrist to middle fingertip is 17.8 cm on this rig (engineering facts).
    EXPECT_NEAR(glm::length(rig.joint_in_model[kMiddleTip] - rig.joint_in_model[kWrist]),
                0.178, 0.005);
    for (uint32_t i : rig.indices) EXPECT_LT(i, rig.num_vertices());
  }
}

TEST(RigLoader, AnatomicalFramesAreOrthonormalAndFollowTheBones) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  for (int j = 0; j < kNumJoints; ++j) {
    const glm::dmat3& r = rig.model_from_joint_rotation[j];
    const glm::dmat3 should_be_identity = glm::transpose(r) * r;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(should_be_identity[a][b], a == b ? 1 : 0, 1e-9);
    EXPECT_NEAR(glm::determinant(r), 1.0, 1e-9);
    const int child = JointChild(j);
    if (child >= 0) {  // local -Z points at the next joint
      const glm::dvec3 bone =
          glm::normalize(rig.joint_in_model[child] - rig.joint_in_model[j]);
      EXPECT_NEAR(glm::dot(-r[2], bone), 1.0, 1e-9) << JointName(j);
    }
  }
  // The WebXR right hand's palm faces -X in model space.
  EXPECT_NEAR(rig.model_from_hand[2][0], -1.0, 0.1);
}

TEST(RigLoader, MissingOrCorruptRigIsAClearError) {
  EXPECT_NE(ErrorOf([] {
              LoadHandRig("/nonexistent/hand.glb", Side::kRight);
            }).find("/nonexistent/hand.glb: no such rig file"),
            std::string::npos);
  const std::string corrupt = testing::TempDir("rig") + "/corrupt.glb";
  WriteFileAtomically(corrupt,
                      std::string("glTF\x02\0\0\0garbage that is not a model", 36));
  const std::string error = ErrorOf([&] { LoadHandRig(corrupt, Side::kRight); });
  EXPECT_NE(error.find(corrupt), std::string::npos) << error;
  // A truncated copy of the real rig.
  const std::string bytes = ReadFileBytes(DefaultRigPath(Side::kRight));
  const std::string truncated = testing::TempDir("rig") + "/truncated.glb";
  WriteFileAtomically(truncated, bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(ErrorOf([&] { LoadHandRig(truncated, Side::kRight); }).find(truncated),
            std::string::npos);
}

TEST(RigLoader, TheWrongSideIsDetected) {
  const std::string error =
      ErrorOf([] { LoadHandRig(DefaultRigPath(Side::kRight), Side::kLeft); });
  EXPECT_NE(error.find("looks like a right hand"), std::string::npos) << error;
}

// Renames every joint of the default rig (nodes and bones) and exports it
// with assimp in another format, as another tool's rig would arrive.
// Skin weights are halved, as a tool that does not normalise them would write.
std::string ExportRenamedRig(const std::string& format, const std::string& extension) {
  Assimp::Importer importer;
  importer.ReadFile(DefaultRigPath(Side::kRight), 0);
  aiScene* scene = importer.GetOrphanedScene();
  EXPECT_NE(scene, nullptr);
  auto rename = [](aiString* name) {
    std::string s = name->C_Str();
    if (JointByName(s) < 0) return;
    std::replace(s.begin(), s.end(), '-', '_');
    name->Set("Bip_" + s);
  };
  std::function<void(aiNode*)> walk = [&](aiNode* node) {
    rename(&node->mName);
    for (unsigned i = 0; i < node->mNumChildren; ++i) walk(node->mChildren[i]);
  };
  walk(scene->mRootNode);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    for (unsigned b = 0; b < scene->mMeshes[m]->mNumBones; ++b) {
      aiBone* bone = scene->mMeshes[m]->mBones[b];
      rename(&bone->mName);
      for (unsigned w = 0; w < bone->mNumWeights; ++w) bone->mWeights[w].mWeight *= 0.5f;
    }
  }
  const std::string path = testing::TempDir("rig") + "/renamed." + extension;
  Assimp::Exporter exporter;
  EXPECT_EQ(exporter.Export(scene, format, path), AI_SUCCESS)
      << exporter.GetErrorString();
  delete scene;
  return path;
}

std::string WriteMapping(bool with_unknown_joint, double metres_per_unit = 1.0,
                         const std::string& wrist_node = "Bip_wrist") {
  Json joints = Json::object();
  for (int j = 0; j < kNumJoints; ++j) {
    std::string theirs = JointName(j);
    std::replace(theirs.begin(), theirs.end(), '-', '_');
    joints[JointName(j)] = "Bip_" + theirs;
  }
  joints["wrist"] = wrist_node;
  if (with_unknown_joint) joints["elbow"] = "Bip_elbow";
  Json mapping = {{"format", "sleight-rig-mapping"},
                  {"version", 1},
                  {"side", "right"},
                  {"metres_per_unit", metres_per_unit},
                  {"joints", joints}};
  const std::string path = testing::TempDir("rig") + "/mapping.json";
  WriteJsonFile(path, mapping);
  return path;
}

TEST(RigLoader, AnotherFormatWithAMappingLoadsTheSameHand) {
  const HandRig reference = LoadDefaultRig(Side::kRight);
  for (const auto& [format, extension] :
       {std::pair<std::string, std::string>{"glb2", "glb"}, {"collada", "dae"}}) {
    SCOPED_TRACE(format);
    const std::string path = ExportRenamedRig(format, extension);
    EXPECT_NE(
        ErrorOf([&] { LoadHandRig(path, Side::kRight); }).find("has no joint 'wrist'"),
        std::string::npos);
    const HandRig rig =
        LoadHandRig(path, Side::kLeft, ReadRigMapping(WriteMapping(false)));
    EXPECT_EQ(rig.side, Side::kRight);  // the mapping's side wins
    EXPECT_EQ(rig.num_triangles(), reference.num_triangles());
    for (int j = 0; j < kNumJoints; ++j)
      EXPECT_LT(glm::length(rig.joint_in_model[j] - reference.joint_in_model[j]), 1e-4)
          << JointName(j);
    for (const glm::vec4& w : rig.weights)  // renormalised after halving
      ASSERT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-5f);
    // A rig in other units: the same hand at twice the size.
    const HandRig doubled =
        LoadHandRig(path, Side::kRight, ReadRigMapping(WriteMapping(false, 2.0)));
    EXPECT_NEAR(
        glm::length(doubled.joint_in_model[kMiddleTip] - doubled.joint_in_model[kWrist]),
        2 * glm::length(reference.joint_in_model[kMiddleTip] -
                        reference.joint_in_model[kWrist]),
        1e-4);
    EXPECT_NEAR(doubled.positions[0].x, 2 * rig.positions[0].x, 1e-5);
    // A mapping naming a node the rig lacks names the mapping's key.
    const std::string missing = WriteMapping(false, 1.0, "Bip_no_such_node");
    const std::string error =
        ErrorOf([&] { LoadHandRig(path, Side::kRight, ReadRigMapping(missing)); });
    EXPECT_NE(error.find(missing + ": key 'joints.wrist'"), std::string::npos) << error;
  }
}

// The default rig changed by `edit` and exported as glb, as a damaged rig
// from another tool would arrive.
std::string ExportEditedRig(const std::string& name,
                            const std::function<void(aiScene*)>& edit) {
  Assimp::Importer importer;
  importer.ReadFile(DefaultRigPath(Side::kRight), 0);
  aiScene* scene = importer.GetOrphanedScene();
  EXPECT_NE(scene, nullptr);
  edit(scene);
  const std::string path = testing::TempDir("rig") + "/" + name + ".glb";
  Assimp::Exporter exporter;
  EXPECT_EQ(exporter.Export(scene, "glb2", path), AI_SUCCESS)
      << exporter.GetErrorString();
  delete scene;
  return path;
}

aiNode* FindNode(aiNode* node, const std::string& name) {
  if (name == node->mName.C_Str()) return node;
  for (unsigned i = 0; i < node->mNumChildren; ++i)
    if (aiNode* found = FindNode(node->mChildren[i], name)) return found;
  return nullptr;
}

TEST(RigLoader, ARigWithoutSkinWeightsIsAClearError) {
  const std::string path = ExportEditedRig("unweighted", [](aiScene* scene) {
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      aiMesh* mesh = scene->mMeshes[m];
      for (unsigned b = 0; b < mesh->mNumBones; ++b) delete mesh->mBones[b];
      delete[] mesh->mBones;
      mesh->mBones = nullptr;
      mesh->mNumBones = 0;
    }
  });
  const std::string error = ErrorOf([&] { LoadHandRig(path, Side::kRight); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_TRUE(error.find("no skin weights") != std::string::npos ||
              error.find("no skinned triangle mesh") != std::string::npos)
      << error;
}

TEST(RigLoader, ARigMissingOneJointNamesIt) {
  const std::string path = ExportEditedRig("no-index-tip", [](aiScene* scene) {
    aiNode* tip = FindNode(scene->mRootNode, "index-finger-tip");
    ASSERT_NE(tip, nullptr);
    tip->mName.Set("something-else");
    for (unsigned m = 0; m < scene->mNumMeshes; ++m)
      for (unsigned b = 0; b < scene->mMeshes[m]->mNumBones; ++b)
        if (std::string(scene->mMeshes[m]->mBones[b]->mName.C_Str()) ==
            "index-finger-tip")
          scene->mMeshes[m]->mBones[b]->mName.Set("something-else");
  });
  const std::string error = ErrorOf([&] { LoadHandRig(path, Side::kRight); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("has no joint 'index-finger-tip'"), std::string::npos) << error;
}

TEST(RigLoader, MappingTwoJointsToOneNodeIsAnError) {
  const std::string path = testing::TempDir("rig") + "/twice.json";
  WriteJsonFile(path,
                Json{{"format", "sleight-rig-mapping"},
                     {"version", 1},
                     {"joints", {{"wrist", "Hand"}, {"index-finger-tip", "Hand"}}}});
  EXPECT_NE(ErrorOf([&] { ReadRigMapping(path); }).find("already mapped to wrist"),
            std::string::npos);
}

TEST(RigLoader, MappingWithAnUnknownJointNamesIt) {
  const std::string path = WriteMapping(true);
  const std::string error = ErrorOf([&] { ReadRigMapping(path); });
  EXPECT_NE(error.find(path), std::string::npos);
  EXPECT_NE(error.find("joints.elbow"), std::string::npos) << error;
}

}  // namespace
}  // namespace sleight
