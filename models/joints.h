// The skeleton's joints and the hand's degrees of freedom.
//
// Joints use the WebXR hand-input names (the default rig's node names); other
// rigs map their names to these with a mapping file (see rig_loader.h).
#pragma once

#include <array>
#include <string>

namespace sleight {

constexpr int kNumJoints = 25;
constexpr int kNumFingers = 5;

enum class Finger { kThumb = 0, kIndex, kMiddle, kRing, kPinky };

// Joint ids: the wrist, then per finger from the palm outward. The thumb has
// metacarpal, proximal, distal, tip; the others metacarpal, proximal,
// intermediate, distal, tip.
enum Joint : int {
  kWrist = 0,
  kThumbMetacarpal,
  kThumbProximal,
  kThumbDistal,
  kThumbTip,
  kIndexMetacarpal,
  kIndexProximal,
  kIndexIntermediate,
  kIndexDistal,
  kIndexTip,
  kMiddleMetacarpal,
  kMiddleProximal,
  kMiddleIntermediate,
  kMiddleDistal,
  kMiddleTip,
  kRingMetacarpal,
  kRingProximal,
  kRingIntermediate,
  kRingDistal,
  kRingTip,
  kPinkyMetacarpal,
  kPinkyProximal,
  kPinkyIntermediate,
  kPinkyDistal,
  kPinkyTip,
};

const char* JointName(int joint);          // "index-finger-phalanx-proximal"
int JointByName(const std::string& name);  // -1 if unknown
int JointParent(int joint);                // -1 for the wrist
int JointChild(int joint);                 // the next joint outward, -1 for tips
Finger FingerOfJoint(int joint);           // the wrist counts as the middle finger's
bool IsTip(int joint);
const char* FingerName(Finger finger);  // "thumb", "index", ...

// Image part labels: 0 background, 1 palm (wrist and the four finger
// metacarpals), then three per finger from the palm outward: thumb
// metacarpal/proximal/distal 2-4, index proximal/intermediate/distal 5-7,
// middle 8-10, ring 11-13, pinky 14-16. Tips belong to their distal phalanx.
constexpr int kNumParts = 17;
int PartOfJoint(int joint);
const char* PartName(int part);

// The 20 finger degrees of freedom of the paper (section 2): per finger MCP
// flexion and abduction, PIP and DIP flexion; for the thumb CMC flexion and
// abduction, MCP and IP flexion. Angles are in degrees.
//
// Sign convention: flexion toward the palm is positive (extension negative).
// Finger abduction is positive away from the middle finger (index toward the
// thumb, ring and pinky toward the little-finger side); the middle finger's
// is positive toward the thumb. Thumb CMC flexion moves the thumb across the
// palm toward the little finger, in the palm's plane; thumb CMC abduction
// lifts it out of the palm's plane, toward the palm side (palmar abduction).
constexpr int kNumFingerDofs = 20;
enum Dof : int {
  kThumbCmcFlex = 0,
  kThumbCmcAbd,
  kThumbMcpFlex,
  kThumbIpFlex,
  kIndexMcpFlex,
  kIndexMcpAbd,
  kIndexPipFlex,
  kIndexDipFlex,
  kMiddleMcpFlex,
  kMiddleMcpAbd,
  kMiddlePipFlex,
  kMiddleDipFlex,
  kRingMcpFlex,
  kRingMcpAbd,
  kRingPipFlex,
  kRingDipFlex,
  kPinkyMcpFlex,
  kPinkyMcpAbd,
  kPinkyPipFlex,
  kPinkyDipFlex,
};

// A finger's k-th DoF (0 MCP flex, 1 MCP abd, 2 PIP flex, 3 DIP flex); not the thumb.
int FingerDof(Finger finger, int k);
const char* DofName(int dof);            // "index_mcp_flex"
int DofByName(const std::string& name);  // -1 if unknown
int JointOfDof(int dof);                 // the joint the DoF rotates
bool IsAbduction(int dof);
Finger FingerOfDof(int dof);

struct DofLimit {
  double min_deg;
  double max_deg;
};
// Anatomical range of motion per DoF; see joints.cc for the sources.
const DofLimit& DofLimits(int dof);

}  // namespace sleight
