#include "models/joints.h"

#include <algorithm>

#include "util/error.h"

namespace sleight {
namespace {

constexpr std::array<const char*, kNumJoints> kJointNames = {
    "wrist",
    "thumb-metacarpal",
    "thumb-phalanx-proximal",
    "thumb-phalanx-distal",
    "thumb-tip",
    "index-finger-metacarpal",
    "index-finger-phalanx-proximal",
    "index-finger-phalanx-intermediate",
    "index-finger-phalanx-distal",
    "index-finger-tip",
    "middle-finger-metacarpal",
    "middle-finger-phalanx-proximal",
    "middle-finger-phalanx-intermediate",
    "middle-finger-phalanx-distal",
    "middle-finger-tip",
    "ring-finger-metacarpal",
    "ring-finger-phalanx-proximal",
    "ring-finger-phalanx-intermediate",
    "ring-finger-phalanx-distal",
    "ring-finger-tip",
    "pinky-finger-metacarpal",
    "pinky-finger-phalanx-proximal",
    "pinky-finger-phalanx-intermediate",
    "pinky-finger-phalanx-distal",
    "pinky-finger-tip",
};

constexpr std::array<const char*, kNumFingerDofs> kDofNames = {
    "thumb_cmc_flex",  "thumb_cmc_abd",  "thumb_mcp_flex",  "thumb_ip_flex",
    "index_mcp_flex",  "index_mcp_abd",  "index_pip_flex",  "index_dip_flex",
    "middle_mcp_flex", "middle_mcp_abd", "middle_pip_flex", "middle_dip_flex",
    "ring_mcp_flex",   "ring_mcp_abd",   "ring_pip_flex",   "ring_dip_flex",
    "pinky_mcp_flex",  "pinky_mcp_abd",  "pinky_pip_flex",  "pinky_dip_flex",
};

// Active range of motion in degrees. Fingers: MCP flexion 90 and
// hyperextension 45, PIP flexion 100, DIP flexion 90 and hyperextension 10,
// thumb MCP flexion 50, thumb IP flexion 80 and hyperextension 20: American
// Academy of Orthopaedic Surgeons, "Joint Motion: Method of Measuring and
// Recording" (1965), the normative values in common clinical use. We narrow
// hyperextension to what a relaxed signer shows (MCP -30) and widen PIP to
// 110 and thumb MCP to 60, which fingerspelling fists reach. MCP abduction:
// about 20 degrees either side of neutral (Hume et al., "Functional range of
// motion of the joints of the hand", J. Hand Surg. 15A, 1990, report 20-25),
// less toward the middle finger. Thumb CMC: abduction 0-70 (AAOS palmar
// abduction, widened to -20..70); flexion across the palm -20 to 70, which
// our rig's thumb needs to reach under the middle and ring fingers (m, n, t)
// and toward the little finger in opposition (AAOS gives 15 of pure
// flexion; opposition adds an axial turn that this 2-DoF joint folds in).
constexpr std::array<DofLimit, kNumFingerDofs> kLimits = {{
    {-20, 70}, {-20, 70}, {-10, 60}, {-20, 80},  // thumb CMC flex/abd, MCP, IP
    {-30, 90}, {-15, 20}, {-5, 110}, {-10, 90},  // index
    {-30, 90}, {-15, 15}, {-5, 110}, {-10, 90},  // middle
    {-30, 90}, {-15, 20}, {-5, 110}, {-10, 90},  // ring
    {-30, 90}, {-15, 30}, {-5, 110}, {-10, 90},  // pinky
}};

constexpr std::array<const char*, kNumParts> kPartNames = {
    "background",          "palm",          "thumb-metacarpal",
    "thumb-proximal",      "thumb-distal",  "index-proximal",
    "index-intermediate",  "index-distal",  "middle-proximal",
    "middle-intermediate", "middle-distal", "ring-proximal",
    "ring-intermediate",   "ring-distal",   "pinky-proximal",
    "pinky-intermediate",  "pinky-distal",
};

void CheckJoint(int joint) {
  SLEIGHT_ASSERT(joint >= 0 && joint < kNumJoints, "bad joint id");
}
void CheckDof(int dof) { SLEIGHT_ASSERT(dof >= 0 && dof < kNumFingerDofs, "bad DoF id"); }

}  // namespace

const char* JointName(int joint) {
  CheckJoint(joint);
  return kJointNames[joint];
}

int JointByName(const std::string& name) {
  for (int j = 0; j < kNumJoints; ++j)
    if (name == kJointNames[j]) return j;
  return -1;
}

bool IsTip(int joint) {
  return joint == kThumbTip || joint == kIndexTip || joint == kMiddleTip ||
         joint == kRingTip || joint == kPinkyTip;
}

static bool IsMetacarpal(int joint) {
  return joint == kThumbMetacarpal || joint == kIndexMetacarpal ||
         joint == kMiddleMetacarpal || joint == kRingMetacarpal ||
         joint == kPinkyMetacarpal;
}

int JointParent(int joint) {
  CheckJoint(joint);
  if (joint == kWrist) return -1;
  return IsMetacarpal(joint) ? kWrist : joint - 1;
}

int JointChild(int joint) {
  CheckJoint(joint);
  if (joint == kWrist) return kMiddleProximal;  // the wrist bone points along the palm
  return IsTip(joint) ? -1 : joint + 1;
}

Finger FingerOfJoint(int joint) {
  CheckJoint(joint);
  if (joint == kWrist) return Finger::kMiddle;
  if (joint <= kThumbTip) return Finger::kThumb;
  return Finger(1 + (joint - kIndexMetacarpal) / 5);
}

const char* FingerName(Finger finger) {
  static constexpr const char* kNames[] = {"thumb", "index", "middle", "ring", "pinky"};
  return kNames[int(finger)];
}

int PartOfJoint(int joint) {
  CheckJoint(joint);
  if (joint == kWrist) return 1;
  if (joint <= kThumbTip) return 2 + std::min(joint - kThumbMetacarpal, 2);
  const int finger = (joint - kIndexMetacarpal) / 5;   // 0 index .. 3 pinky
  const int segment = (joint - kIndexMetacarpal) % 5;  // 0 metacarpal .. 4 tip
  if (segment == 0) return 1;
  return 5 + finger * 3 + std::min(segment - 1, 2);
}

const char* PartName(int part) {
  SLEIGHT_ASSERT(part >= 0 && part < kNumParts, "bad part label");
  return kPartNames[part];
}

const char* DofName(int dof) {
  CheckDof(dof);
  return kDofNames[dof];
}

int DofByName(const std::string& name) {
  for (int d = 0; d < kNumFingerDofs; ++d)
    if (name == kDofNames[d]) return d;
  return -1;
}

int FingerDof(Finger finger, int k) {
  SLEIGHT_ASSERT(finger != Finger::kThumb && k >= 0 && k < 4,
                 "FingerDof is for the four fingers");
  return 4 + 4 * (int(finger) - 1) + k;
}

int JointOfDof(int dof) {
  CheckDof(dof);
  if (dof < 4) {
    static constexpr int kThumb[] = {kThumbMetacarpal, kThumbMetacarpal, kThumbProximal,
                                     kThumbDistal};
    return kThumb[dof];
  }
  const int finger = (dof - 4) / 4, k = (dof - 4) % 4;
  const int proximal = kIndexProximal + 5 * finger;
  return k <= 1 ? proximal : proximal + (k - 1);
}

bool IsAbduction(int dof) {
  CheckDof(dof);
  return dof == kThumbCmcAbd || (dof >= 4 && (dof - 4) % 4 == 1);
}

Finger FingerOfDof(int dof) {
  CheckDof(dof);
  return dof < 4 ? Finger::kThumb : Finger(1 + (dof - 4) / 4);
}

const DofLimit& DofLimits(int dof) {
  CheckDof(dof);
  return kLimits[dof];
}

}  // namespace sleight
