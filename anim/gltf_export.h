// A glTF 2.0 file of a track through assimp's exporter: the user's hand
// mesh skinned to the 25-joint skeleton (the BVH's: world-aligned rest
// axes, offsets from the profile's rest skeleton, metres) and one animation
// with a rotation key per joint per frame and the wrist's translation.
// Viewers skin it exactly as Sleight's renderer does (linear blend).
#pragma once

#include <string>
#include <vector>

#include "fit/user_profile.h"
#include "models/hand_pose.h"
#include "models/hand_rig.h"

namespace sleight {

// `path` ending in .gltf (with a .bin beside it) or .glb. FileError if
// assimp cannot write it.
void WriteGltf(const std::string& path, const HandRig& rig, const UserProfile& profile,
               const std::vector<HandPose>& poses, double fps);

// The same scene as FBX 7.4, ASCII (assimp's "fbxa" exporter), for Maya,
// Unity and MotionBuilder: `path` ending in .fbx. Not binary: the binary
// FBX of Debian 12's assimp (5.2.5) misses the null records that end each
// nested list (assimp issue 4686), and no reader takes it. Blender reads
// only binary FBX: give it the glTF.
void WriteFbx(const std::string& path, const HandRig& rig, const UserProfile& profile,
              const std::vector<HandPose>& poses, double fps);

// The poses back from such a file (glTF or FBX), loaded with assimp (for
// checking an export; FileError if it is not one of ours).
std::vector<HandPose> PosesFromGltf(const std::string& path, const HandRig& rig,
                                    const HandShape& shape, int* frames_in_file = nullptr,
                                    int* joints_in_file = nullptr);

}  // namespace sleight
