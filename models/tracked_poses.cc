#include "models/tracked_poses.h"

#include <algorithm>

#include "util/json_file.h"

namespace sleight {

std::vector<TrackedPose> ReadHandyPoses(const std::string& path) {
  const Json json = ReadJsonFile(path);
  const JsonView root(json, path);
  const std::vector<JsonView> names = root.At("jointNames").Elements();
  if (names.size() != size_t(kNumJoints))
    root.At("jointNames").Fail("expected 25 joint names");
  std::array<int, kNumJoints> ours{};
  for (int i = 0; i < kNumJoints; ++i) {
    ours[i] = JointByName(names[i].String());
    if (ours[i] < 0) names[i].Fail("unknown joint");
  }
  std::vector<TrackedPose> poses;
  for (const JsonView& entry : root.At("poses").Elements()) {
    const std::vector<JsonView> positions = entry.At("jointPositions").Elements();
    if (positions.size() != size_t(kNumJoints))
      continue;  // partial recordings (a pinch of 10)
    TrackedPose pose;
    for (const JsonView& n : entry.At("names").Elements())
      pose.names.push_back(n.String());
    const std::string side = entry.At("handedness").String();
    if (side != "left" && side != "right")
      entry.At("handedness").Fail("expected left or right");
    pose.side = ParseSide(side);
    for (int i = 0; i < kNumJoints; ++i) {
      const std::vector<double> mm = positions[i].Numbers(3);
      pose.joints[ours[i]] = glm::dvec3(mm[0], mm[1], mm[2]) * 0.001;
    }
    poses.push_back(std::move(pose));
  }
  return poses;
}

const TrackedPose* FindTracked(const std::vector<TrackedPose>& poses,
                               const std::string& name, Side side) {
  for (const TrackedPose& pose : poses) {
    if (pose.side != side) continue;
    if (std::find(pose.names.begin(), pose.names.end(), name) != pose.names.end())
      return &pose;
  }
  return nullptr;
}

}  // namespace sleight
