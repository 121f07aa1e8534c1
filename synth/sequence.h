// Synthetic fingerspelling sequences with known truth: a word signed letter
// by letter, each letter held, the transitions interpolated through the
// library's disengagement configurations (paper, section 3), the hand
// drifting slowly in view, rendered with a user's hand as video frames.
// Tests and the tracker's evaluation use them as footage of known motion.
//
// Frames: the world frame is the camera frame. The camera sits at the
// origin looking along -Z with +Y up (camera.h), so cam_from_world is the
// identity, and each frame's HandPose is exactly what the renderer drew:
// translation_m is the wrist in camera coordinates (z < 0 in front of the
// camera), yaw/pitch/roll and the 20 angles as in hand_pose.h.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fit/user_profile.h"
#include "models/collision.h"
#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "models/pose_library.h"
#include "render/camera.h"
#include "util/image.h"
#include "util/json_file.h"

namespace sleight {

struct SequenceOptions {
  std::string word = "today";  // static letters only: a-y without j
  double fps = 30;             // frames a second (video rate, drift time base)
  int hold_frames = 10;        // frames each letter is held
  int transition_frames = 6;   // frames between two letters' holds
  int lead_frames = 6;  // more of the first letter at the start, the last at the end
  int width = 640, height = 480;                     // image size
  double vertical_fov_deg = kDefaultVerticalFovDeg;  // perspective camera
  double yaw_range_deg = 25;   // slow drift of the yaw (out of plane) within +- this
  double roll_range_deg = 10;  // slow drift of the in-plane rotation within +- this
  double translation_px = 40;  // slow drift of the palm centre in the image, +- pixels
  double distance_m = kDefaultCameraDistanceM;  // camera to palm centre
  double distance_jitter = 0.08;    // slow drift of the distance within +- this, relative
  double noise_sigma = 3;           // camera noise, grey levels
  double perturbation_scale = 0.5;  // of the database's finger sigmas; 0: library letters
  uint64_t seed = 7;   // every random choice: perturbations, drift, background, noise
  void Check() const;  // OptionError naming the option and the constraint
};

// The truth of one frame.
struct SequenceFrame {
  int index = 0;
  std::string label;  // the letter during its hold frames, "" during transitions
  HandPose pose;      // all 26 parameters, in the camera frame (see the top of this file)
};

// Every frame's pose: each letter's library configuration (with its wrist
// orientation) mildly perturbed per occurrence and held; between letters the
// fingers move at constant speed along PlanTransition's keys, the wrist
// straight from one letter's orientation to the next. The view (yaw, roll,
// position, distance) drifts slowly over all frames. Deterministic from
// options.seed. OptionError for bad options or a letter the library lacks.
std::vector<SequenceFrame> PlanSequence(const PoseLibrary& library,
                                        const CollisionChecker& checker,
                                        const SequenceOptions& options);

// The fixed camera every frame is rendered with: VideoCamera of the
// options' size and field of view (render/camera_json.h), checked.
Camera SequenceCamera(const SequenceOptions& options);

// Renders each frame (RGB, width x height): the profile's texture shaded by a
// light fixed to the camera, on a plain background colour (from the seed) that
// the profile's skin model does not take for skin, plus Gaussian camera noise.
// Calls sink in frame order, on the calling thread (which owns the renderer).
// The rig must be the profile's hand (OptionError otherwise).
void RenderSequence(const HandRig& rig, const UserProfile& profile,
                    const std::vector<SequenceFrame>& frames,
                    const SequenceOptions& options,
                    const std::function<void(int index, const Image8& rgb)>& sink);

// The truth file: {"format": "sleight-sequence", "version": 1, "word": ...,
// "fps": ..., "width": ..., "height": ..., "hand": "right", "shape": {...},
// "camera": <the video camera block, render/camera_json.h, as track.json's>,
// "frames": [{"index": 0, "label": "t", "pose": PoseToJson(pose)}, ...]}.
struct SequenceTruth {
  std::string word;
  double fps = 30;
  int width = 0, height = 0;
  double vertical_fov_deg = kDefaultVerticalFovDeg;
  Side hand = Side::kRight;
  HandShape shape;
  Camera camera;
  std::vector<SequenceFrame> frames;
};

SequenceTruth MakeSequenceTruth(const SequenceOptions& options,
                                const UserProfile& profile,
                                const std::vector<SequenceFrame>& frames);
void WriteSequenceTruth(const std::string& path, const SequenceTruth& truth);  // atomic
// FileError naming the file and key for anything missing or malformed.
SequenceTruth ReadSequenceTruth(const std::string& path);
SequenceTruth SequenceTruthFromJson(const JsonView& view);

// One line per frame: its letter, or "-" for a transition frame.
std::string SequenceLabelsText(const std::vector<SequenceFrame>& frames);

}  // namespace sleight
