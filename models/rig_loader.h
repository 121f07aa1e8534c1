// Loading a rigged hand with assimp (glTF, FBX, COLLADA, ...). assimp's types
// stay inside rig_loader.cc.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "models/hand_rig.h"
#include "util/json_file.h"

namespace sleight {

// How another rig's names map to ours. JSON:
//   {"format": "sleight-rig-mapping", "version": 1, "side": "right",
//    "metres_per_unit": 0.01,
//    "joints": {"wrist": "Hand_R", "thumb-metacarpal": "Thumb1_R", ...}}
// Keys of "joints" are our joint names (joints.h); joints left out keep our
// name. Bones of the rig that map to none of our joints hand their skin
// weights to their nearest mapped ancestor.
struct RigMapping {
  std::string source;  // the mapping file, for error messages
  std::optional<Side> side;
  double metres_per_unit = 1.0;
  std::map<int, std::string> node_by_joint;  // our Joint id -> the rig's node name
};
RigMapping ReadRigMapping(const std::string& path);
RigMapping RigMappingFromJson(const JsonView& root);  // the source is root.file()

// Loads a rig; every failure is a FileError naming `path` (or the mapping).
HandRig LoadHandRig(const std::string& path, Side side, const RigMapping& mapping = {});

// The default rig: assets/rig/{left,right}.glb (the WebXR generic hand).
std::string DefaultRigPath(Side side);
HandRig LoadDefaultRig(Side side);

// --rig PATH [--rig-mapping MAP] or the default; `side` is overridden by the
// mapping's side if it has one.
HandRig LoadRigFromOptions(const std::string& rig_path, const std::string& mapping_path,
                           Side side);

}  // namespace sleight
