// A hand pose: the 6 wrist DoF plus the 20-DoF configuration (paper, section 2).
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <string>

#include "models/joints.h"
#include "util/json_file.h"

namespace sleight {

// The paper's 26 parameters. The wrist sits at `translation_m` in the world
// frame; the hand's rotation is world_from_hand = Rz(roll) * Rx(pitch) * Ry(yaw):
// yaw turns the hand about its own long axis (out of plane, the paper's
// view angle), pitch tilts it toward or away from the camera, roll turns it
// in the image plane. In the hand frame at rest the fingers point along +Y,
// the palm faces +Z (toward a camera on the +Z axis), and +X points to the
// thumb side for a right hand (the little-finger side for a left hand).
struct HandPose {
  glm::dvec3 translation_m{0.0};  // wrist position in the world frame, metres
  double yaw_deg = 0;             // about the hand's long axis
  double pitch_deg = 0;           // about the world X axis
  double roll_deg = 0;            // about the world Z (viewing) axis
  std::array<double, kNumFingerDofs> angles_deg{};  // indexed by Dof; see joints.h

  double& angle(Dof dof) { return angles_deg[dof]; }
  double angle(Dof dof) const { return angles_deg[dof]; }
  // Named access for the four fingers (not the thumb) and the thumb.
  double& mcp_flex(Finger f) { return angles_deg[FingerDof(f, 0)]; }
  double& mcp_abd(Finger f) { return angles_deg[FingerDof(f, 1)]; }
  double& pip_flex(Finger f) { return angles_deg[FingerDof(f, 2)]; }
  double& dip_flex(Finger f) { return angles_deg[FingerDof(f, 3)]; }
  double& thumb_cmc_flex() { return angles_deg[kThumbCmcFlex]; }
  double& thumb_cmc_abd() { return angles_deg[kThumbCmcAbd]; }
  double& thumb_mcp_flex() { return angles_deg[kThumbMcpFlex]; }
  double& thumb_ip_flex() { return angles_deg[kThumbIpFlex]; }

  // The 26 parameters as one vector: translation (3), yaw, pitch, roll, then
  // the 20 angles. Used by optimisers, interpolation and exports.
  static constexpr int kNumParams = 6 + kNumFingerDofs;
  std::array<double, kNumParams> ToVector() const;
  static HandPose FromVector(const std::array<double, kNumParams>& v);
  static const char* ParamName(int index);  // "tx", ..., "index_mcp_flex"

  // Clamps every angle into its DofLimits.
  void Clamp();
  // Throws OptionError naming the first DoF outside its limits (or a
  // non-finite value).
  void Check() const;

  bool operator==(const HandPose&) const = default;
};

// JSON: {"format": "sleight-pose", "version": 1,
//        "wrist": {"translation_m": [x, y, z], "yaw_deg": 0, "pitch_deg": 0, "roll_deg":
//        0}, "angles_deg": {"index_mcp_flex": 30, ...}}
// Angles left out are 0; unknown keys and angles outside their limits are
// errors naming the file and key.
Json PoseToJson(const HandPose& pose);
HandPose PoseFromJson(const JsonView& json);  // checks format and version
HandPose ReadPose(const std::string& path);
void WritePose(const std::string& path, const HandPose& pose);

// The "angles_deg" object alone (also used by the pose library).
Json AnglesToJson(const HandPose& pose);
void AnglesFromJson(const JsonView& angles, HandPose* pose);

}  // namespace sleight
