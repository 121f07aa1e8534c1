#include "anim/export.h"

#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <random>

#include "anim/gltf_export.h"
#include "fit/user_profile.h"
#include "models/kinematics.h"
#include "models/rig_loader.h"
#include "render/renderer.h"
#include "render/skinning.h"
#include "tests/support/test_support.h"
#include "util/error.h"
#include "util/image.h"
#include "util/json_file.h"

namespace sleight {
namespace {

std::vector<HandPose> RandomPoses(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<HandPose> poses;
  for (int i = 0; i < n; ++i) {
    HandPose p;
    for (int d = 0; d < kNumFingerDofs; ++d) {
      const DofLimit& l = DofLimits(d);
      p.angles_deg[d] = std::uniform_real_distribution<double>(l.min_deg, l.max_deg)(rng);
    }
    std::uniform_real_distribution<double> angle(-80, 80);
    p.yaw_deg = angle(rng);
    p.pitch_deg = angle(rng) / 2;
    p.roll_deg = angle(rng) * 2;
    p.translation_m = {0.02 * angle(rng) / 80, 0.03, -0.5};
    poses.push_back(p);
  }
  return poses;
}

class BvhTest : public ::testing::Test {
 protected:
  BvhTest() : rig_(LoadDefaultRig(Side::kRight)) {
    shape_.finger_length[1] = 1.1;
    shape_.scale = 1.2;
  }
  // Each pose read back from an export renders like the pose itself: the
  // masks overlap with an IoU above `min_iou`.
  void ExpectRendersAlike(const std::vector<HandPose>& poses,
                          const std::vector<HandPose>& back, double min_iou) {
    ASSERT_EQ(back.size(), poses.size());
    Renderer renderer(rig_);
    for (size_t i = 0; i < poses.size(); ++i) {
      RenderRequest request;
      request.shape = shape_;
      request.camera.intrinsics = IntrinsicsFromFov(160, 120, 30);
      request.pose = poses[i];
      const Image8 direct = renderer.Render(request).mask;
      request.pose = back[i];
      EXPECT_GT(MaskIoU(direct, renderer.Render(request).mask), min_iou) << "frame " << i;
    }
  }
  HandRig rig_;
  HandShape shape_;
};

TEST_F(BvhTest, RoundTripsThePosesExactly) {
  const std::vector<HandPose> poses = RandomPoses(12, testing::kTestSeed);
  const BvhMotion motion = MakeBvh(rig_, shape_, poses, 30);
  const BvhMotion parsed = ParseBvh(BvhText(motion), "mem.bvh");
  ASSERT_EQ(parsed.joints.size(), size_t(kNumJoints));
  ASSERT_EQ(parsed.frames.size(), poses.size());
  EXPECT_NEAR(parsed.frame_time, 1.0 / 30, 1e-9);
  EXPECT_EQ(parsed.channel_count(), 6 + 3 * (kNumJoints - 1));
  const std::vector<HandPose> back = PosesFromBvh(rig_, shape_, parsed, "mem.bvh");
  for (size_t i = 0; i < poses.size(); ++i) {
    for (int d = 0; d < kNumFingerDofs; ++d)
      EXPECT_NEAR(back[i].angles_deg[d], poses[i].angles_deg[d], 1e-3) << d;
    EXPECT_NEAR(glm::length(back[i].translation_m - poses[i].translation_m), 0, 1e-7);
    EXPECT_NEAR(std::remainder(back[i].roll_deg - poses[i].roll_deg, 360), 0, 1e-3);
    EXPECT_NEAR(back[i].pitch_deg, poses[i].pitch_deg, 1e-3);
  }
}

TEST_F(BvhTest, JointsLandWhereTheRigPutsThem) {
  // Forward kinematics of the BVH itself: offsets turned by the ancestors'
  // rotations reach the rig's joint positions.
  const std::vector<HandPose> poses = RandomPoses(3, testing::kTestSeed + 1);
  const BvhMotion m = MakeBvh(rig_, shape_, poses, 30);
  for (size_t f = 0; f < poses.size(); ++f) {
    const PosedSkeleton s = PoseSkeleton(rig_, shape_, poses[f]);
    std::vector<glm::dmat3> g(kNumJoints);
    std::vector<glm::dvec3> p(kNumJoints);
    size_t v = 3;
    for (int j = 0; j < kNumJoints; ++j, v += 3) {
      const glm::dmat3 local =
          RotationZxyDeg(m.frames[f][v], m.frames[f][v + 1], m.frames[f][v + 2]);
      const int parent = m.joints[j].parent;
      g[j] = parent < 0 ? local : g[parent] * local;
      p[j] = parent < 0
                 ? glm::dvec3(m.frames[f][0], m.frames[f][1], m.frames[f][2]) / 100.0
                 : p[parent] + g[parent] * m.joints[j].offset / 100.0;
      EXPECT_NEAR(glm::length(p[j] - s.joint_in_world(j)), 0, 1e-6) << JointName(j);
    }
  }
}

TEST_F(BvhTest, ARenderOfTheExportMatchesTheDirectRender) {
  const std::vector<HandPose> poses = RandomPoses(4, testing::kTestSeed + 2);
  const std::vector<HandPose> back = PosesFromBvh(
      rig_, shape_, ParseBvh(BvhText(MakeBvh(rig_, shape_, poses, 30)), "mem.bvh"),
      "mem.bvh");
  ExpectRendersAlike(poses, back, 0.995);
}

TEST_F(BvhTest, GltfLoadsBackWithTheAnimationAndReRendersTheSame) {
  const std::vector<HandPose> poses = RandomPoses(5, testing::kTestSeed + 3);
  UserProfile profile = SyntheticProfile(Side::kRight, 3);
  profile.shape = shape_;
  const std::string dir = testing::TempDir("gltf");
  for (const char* name : {"/m.gltf", "/m.glb"}) {
    SCOPED_TRACE(name);
    WriteGltf(dir + name, rig_, profile, poses, 30);
    int frames = 0, joints = 0;
    const std::vector<HandPose> back =
        PosesFromGltf(dir + name, rig_, shape_, &frames, &joints);
    EXPECT_EQ(frames, int(poses.size()));
    EXPECT_EQ(joints, kNumJoints);
    for (size_t i = 0; i < poses.size(); ++i)
      for (int d = 0; d < kNumFingerDofs; ++d)
        EXPECT_NEAR(back[i].angles_deg[d], poses[i].angles_deg[d], 0.05) << d;
    ExpectRendersAlike(poses, back, 0.99);
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/m.bin"));  // the .gltf's buffer beside it
  // A viewer's skinning of the exported mesh (node transforms from the
  // animation's keys times the bones' offsets) puts the vertices where
  // Sleight's renderer does.
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(dir + "/m.glb", 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 1u);
  const aiMesh* mesh = scene->mMeshes[0];
  ASSERT_EQ(mesh->mNumVertices, rig_.num_vertices());
  const aiAnimation* animation = scene->mAnimations[0];
  for (size_t f = 0; f < poses.size(); f += 2) {
    std::map<std::string, aiMatrix4x4> local;
    for (unsigned c = 0; c < animation->mNumChannels; ++c) {
      const aiNodeAnim* a = animation->mChannels[c];
      aiMatrix4x4 t, r(a->mRotationKeys[f].mValue.GetMatrix());
      aiMatrix4x4::Translation(
          a->mPositionKeys[std::min<size_t>(f, a->mNumPositionKeys - 1)].mValue, t);
      local[a->mNodeName.C_Str()] = t * r;
    }
    std::map<std::string, aiMatrix4x4> global;
    std::function<void(const aiNode*, const aiMatrix4x4&)> walk =
        [&](const aiNode* node, const aiMatrix4x4& parent) {
          const auto it = local.find(node->mName.C_Str());
          const aiMatrix4x4 g =
              parent * (it == local.end() ? node->mTransformation : it->second);
          global[node->mName.C_Str()] = g;
          for (unsigned i = 0; i < node->mNumChildren; ++i) walk(node->mChildren[i], g);
        };
    walk(scene->mRootNode, aiMatrix4x4());
    std::vector<aiVector3D> skinned(mesh->mNumVertices, aiVector3D(0, 0, 0));
    for (unsigned b = 0; b < mesh->mNumBones; ++b) {
      const aiBone* bone = mesh->mBones[b];
      const aiMatrix4x4 m = global[bone->mName.C_Str()] * bone->mOffsetMatrix;
      for (unsigned w = 0; w < bone->mNumWeights; ++w)
        skinned[bone->mWeights[w].mVertexId] +=
            bone->mWeights[w].mWeight *
            (m * mesh->mVertices[bone->mWeights[w].mVertexId]);
    }
    std::vector<SkinnedVertex> ours;
    SkinMesh(rig_, PoseSkeleton(rig_, shape_, poses[f]), &ours, false);
    double worst = 0;
    for (size_t v = 0; v < ours.size(); ++v) {
      const glm::vec3 p = ours[v].position_in_world;
      worst = std::max(worst, double((skinned[v] - aiVector3D(p.x, p.y, p.z)).Length()));
    }
    EXPECT_LT(worst, 5e-4) << "frame " << f;  // half a millimetre
  }
  EXPECT_THROW(WriteGltf(dir + "/m.obj", rig_, profile, poses, 30), OptionError);
  // A .gltf's buffer URI is percent-encoded (#18 item 10): "my hand.bin"
  // is not a valid URI, "my%20hand.bin" is.
  WriteGltf(dir + "/my hand.gltf", rig_, profile, poses, 30);
  EXPECT_TRUE(std::filesystem::exists(dir + "/my hand.bin"));
  EXPECT_EQ(ReadJsonFile(dir + "/my hand.gltf")["buffers"][0]["uri"], "my%20hand.bin");
}

TEST_F(BvhTest, FbxLoadsBackWithTheSkeletonAndEveryFrame) {
  // #15 item 5: FBX through assimp's exporter, for Maya and Unity (ASCII:
  // Debian's assimp 5.2.5 writes binary FBX it cannot read back, its
  // issue 4686). Read back
  // with assimp: the 25 joints, one animation, a key per frame, the poses.
  const std::vector<HandPose> poses = RandomPoses(6, testing::kTestSeed + 4);
  UserProfile profile = SyntheticProfile(Side::kRight, 3);
  profile.shape = shape_;
  const std::string path = testing::TempDir("fbx") + "/m.fbx";
  WriteFbx(path, rig_, profile, poses, 30);
  int frames = 0, joints = 0;
  const std::vector<HandPose> back = PosesFromGltf(path, rig_, shape_, &frames, &joints);
  EXPECT_EQ(frames, int(poses.size()));
  EXPECT_EQ(joints, kNumJoints);
  ExpectRendersAlike(poses, back, 0.99);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 1u);
  EXPECT_EQ(scene->mMeshes[0]->mNumFaces,
            rig_.num_triangles());               // (FBX's vertices are per corner)
  EXPECT_GE(scene->mMeshes[0]->mNumBones, 16u);  // the joints that carry skin weights
  EXPECT_THROW(WriteFbx(testing::TempDir("fbx") + "/m.glb", rig_, profile, poses, 30),
               OptionError);
}

TEST(Bvh, MalformedFilesNameTheLine) {
  const auto error = [](const std::string& text) {
    return testing::ErrorOf([&] { ParseBvh(text, "x.bvh"); });
  };
  EXPECT_NE(error("").find("x.bvh"), std::string::npos);
  EXPECT_NE(error("HIERARCHY\nROOT a\n{\nOFFSET 0 0 zero").find("line 4"),
            std::string::npos);
  EXPECT_NE(error("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Wrotation\n}\n")
                .find("Wrotation"),
            std::string::npos);
  const std::string ok =
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: "
      "2\nFrame Time: 0.1\n";
  EXPECT_NO_THROW(ParseBvh(ok + "1\n2\n", "x.bvh"));
  EXPECT_NE(error(ok + "1\n").find("x.bvh"), std::string::npos);  // too few values
  EXPECT_NE(error(ok + "1\n2\n3\n").find("more values"), std::string::npos);
  EXPECT_NE(error("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 9").find("count"),
            std::string::npos);
  // Ten million frames of nothing took 800 MB and 6 s (found by review of anim/bvh_fuzz).
  EXPECT_NE(error("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\nMOTION\nFrames: "
                  "10000000\nFrame Time: 0.1\n")
                .find("line 8: frames, but no joint has channels"),
            std::string::npos);
  // Not this hand's skeleton.
  const HandRig rig = LoadDefaultRig(Side::kRight);
  EXPECT_THROW(PosesFromBvh(rig, {}, ParseBvh(ok + "1\n2\n", "x.bvh"), "x.bvh"),
               FileError);
}

}  // namespace
}  // namespace sleight
