#include "models/basic_poses.h"

#include <algorithm>
#include <filesystem>

#include "models/pose_library.h"
#include "util/error.h"

namespace sleight {
namespace {

void SetFinger(HandPose* pose, Finger finger, double mcp, double abd, double pip,
               double dip) {
  const int base = 4 + 4 * (int(finger) - 1);
  pose->angles_deg[base + 0] = mcp;
  pose->angles_deg[base + 1] = abd;
  pose->angles_deg[base + 2] = pip;
  pose->angles_deg[base + 3] = dip;
}

void SetThumb(HandPose* pose, double cmc_flex, double cmc_abd, double mcp, double ip) {
  pose->angle(kThumbCmcFlex) = cmc_flex;
  pose->angle(kThumbCmcAbd) = cmc_abd;
  pose->angle(kThumbMcpFlex) = mcp;
  pose->angle(kThumbIpFlex) = ip;
}

void CurlFingers(HandPose* pose) {
  for (Finger f : {Finger::kIndex, Finger::kMiddle, Finger::kRing, Finger::kPinky})
    SetFinger(pose, f, 85, 0, 100, 65);
}

}  // namespace

const std::vector<std::string>& BasicPoseNames() {
  static const std::vector<std::string> kNames = {"rest", "open", "relaxed", "fist",
                                                  "point"};
  return kNames;
}

HandPose BasicPose(const std::string& name) {
  HandPose pose;
  if (name == "rest") return pose;
  if (name == "open") {
    SetFinger(&pose, Finger::kIndex, 0, 12, 0, 0);
    SetFinger(&pose, Finger::kMiddle, 0, 0, 0, 0);
    SetFinger(&pose, Finger::kRing, 0, 10, 0, 0);
    SetFinger(&pose, Finger::kPinky, 0, 20, 0, 0);
    SetThumb(&pose, -10, 20, 0, 0);
  } else if (name == "relaxed") {
    for (Finger f : {Finger::kIndex, Finger::kMiddle, Finger::kRing, Finger::kPinky})
      SetFinger(&pose, f, 20 + 5 * int(f), 0, 30, 15);
    SetThumb(&pose, 10, 15, 10, 10);
  } else if (name == "fist") {
    CurlFingers(&pose);
    SetThumb(&pose, 35, 20, 40, 30);
  } else if (name == "point") {
    CurlFingers(&pose);
    SetFinger(&pose, Finger::kIndex, 0, 0, 0, 0);
    SetThumb(&pose, 35, 20, 40, 30);
  } else {
    std::string names;
    for (const std::string& n : BasicPoseNames())
      names += (names.empty() ? "" : ", ") + n;
    throw OptionError(
        "pose: '" + name +
        "' is neither a pose file, a library entry (a-y, 1-5, ...) nor a basic pose (" +
        names + ")");
  }
  return pose;
}

HandPose PoseFromNameOrFile(const std::string& name_or_path) {
  const auto& names = BasicPoseNames();
  if (std::find(names.begin(), names.end(), name_or_path) != names.end())
    return BasicPose(name_or_path);
  if (PoseLibrary::Builtin().Has(name_or_path))
    return PoseLibrary::Builtin().Get(name_or_path).pose;
  std::error_code ec;
  const bool is_file = std::filesystem::exists(name_or_path, ec);
  if (!is_file && name_or_path.find(".json") == std::string::npos &&
      name_or_path.find('/') == std::string::npos)
    return BasicPose(name_or_path);  // gives the error listing the names
  return ReadPose(name_or_path);
}

}  // namespace sleight
