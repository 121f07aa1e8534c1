// The stages of Tracker::Solve (paper, sections 2, 3 and 6), in the order
// it runs them: the frame decisions, the configurations of the familiar
// frames and their interpolation, the geometry of the matched views, the
// in-plane rotation, the wrist's depth and position, and the smoothing.
// Each works on plain per-frame vectors (entry k is frame k), so that it can
// be tried on hand-made inputs. Labels are indices into the model's labels;
// -1 is none.
//
// Frames: poses and wrist positions are in the video camera's frame
// (tracker.h); pixels as in camera.h.
#pragma once

#include <functional>
#include <glm/glm.hpp>
#include <vector>

#include "models/hand_pose.h"
#include "models/pose_library.h"
#include "models/transitions.h"
#include "render/camera.h"
#include "track/model.h"
#include "track/tracker.h"

namespace sleight {

// ---- Section 6: the frame decisions.

// A letter for frame k if an absolute majority of the `window` frames
// centred on it have it, else -1.
std::vector<int> MajorityFilter(const std::vector<int>& labels, int window);
// Section 3: every change of letter takes at least f_min frames; shorter
// gaps are widened about their middle (keeping a frame of each letter).
void EnforceMinimumTransition(std::vector<int>* labels, int f_min);

struct FrameDecisions {
  std::vector<int>
      raw;  // the nearest view's label; -1 without a hand or beyond familiar_distance
  std::vector<int>
      letters;  // after the ambiguous views, MajorityFilter and EnforceMinimumTransition
};
// A match in one of the model's ambiguous views keeps the previous
// unambiguous interpretation if the view is ambiguous with it (a side view
// of v after a w stays w); the interpretation does not carry across an
// unfamiliar frame.
FrameDecisions DecideFrames(const std::vector<FrameObservation>& frames,
                            const TrackModel& model, double familiar_distance,
                            int majority_window, int f_min);

// ---- Sections 2.2 and 3: the finger configuration.

// Each frame's configuration where it has a letter: the library's pose of
// the letter, or with `from_sample` (TrackerOptions::configuration
// "sample") the matched sample's own angles when the sample is of that
// letter and has a pose (which also stands in for a letter the library
// lacks). HandPose{} where there is no letter.
std::vector<HandPose> FamiliarConfigurations(const std::vector<FrameObservation>& frames,
                                             const std::vector<int>& letters,
                                             const TrackModel& model,
                                             const PoseLibrary& library,
                                             bool from_sample);

// The plan between two letters (Tracker's cache of PlanTransition).
using TransitionPlanner = std::function<const TransitionPlan&(int from, int to)>;
// Fills the frames without a letter: between two familiar frames of
// different letters through the plan's keys (its ends replaced by the two
// frames' configurations; key i of m at frame round(previous + (k -
// previous) i / m), so one disengagement lands on the rounded midpoint),
// else straight; before the first and after the last familiar frame a copy
// of it; `rest` everywhere if no frame has a letter.
void InterpolateConfigurations(const std::vector<int>& letters,
                               const TransitionPlanner& plan, const HandPose& rest,
                               std::vector<HandPose>* configurations);

// ---- Section 2.1: the view, the in-plane rotation, depth and position.

// The geometric parameters a familiar frame reads off its matched view, and
// the others interpolate.
struct ViewGeometry {
  double yaw = 0, pitch = 0,
         roll =
             0;  // the hand in the camera, degrees (roll before the in-plane correction)
  double size = 0;  // wrist depth x circum-radius / focal (metres): depth = size * f / r
  double offset_u = 0,
         offset_v = 0;  // (wrist - circle centre) / circum-radius, in the view's image
  double rotation_gain = 0;  // section 2.1's rho for this view
};
// Angles along the shorter way round.
ViewGeometry LerpView(const ViewGeometry& a, const ViewGeometry& b, double t);

struct MatchedViews {
  std::vector<bool>
      matched;  // the match is the frame's letter, with a pose, focal length and circle
  std::vector<ViewGeometry> geometry;  // where matched
  // alpha': the view's roll turned by the angle between the frame's and
  // the view's major axes (where matched).
  std::vector<double> roll_target_deg;
};
// rho rises linearly with the view's axis ratio from 0 at `ratio_low` to 1
// at `ratio_high` (a round view says little about its rotation).
MatchedViews MatchViews(const std::vector<FrameObservation>& frames,
                        const std::vector<int>& letters,
                        const std::vector<SampleRecord>& samples, double ratio_low,
                        double ratio_high);
// Every frame's view: the matched ones, interpolated between and copied
// beyond them; with none matched, a front view at the samples' median size
// (0.06 without samples) with the wrist 0.7 radii below the centre.
std::vector<ViewGeometry> FillViews(const MatchedViews& views,
                                    const std::vector<SampleRecord>& samples);
// The in-plane rotation w_k = w_{k-1} + rho_k (alpha'_k - w_{k-1}) over the
// matched frames (the first takes its alpha'), interpolated between them
// and copied beyond; 0 everywhere with none matched. Degrees.
std::vector<double> InPlaneRotation(const MatchedViews& views);
// The wrist in the camera's frame where a hand was found: depth from the
// circle's radius (weak perspective, z = size f / r); in the image, the
// circle's centre plus the view's wrist offset turned by the frame's
// in-plane angle less the view's own. Interpolated over frames without a
// hand; kDefaultCameraDistanceM straight ahead if none has one.
std::vector<glm::dvec3> WristPositions(const std::vector<FrameObservation>& frames,
                                       const std::vector<ViewGeometry>& views,
                                       const std::vector<double>& roll_deg,
                                       const Intrinsics& camera);

// ---- Section 6: smoothing.

struct SmoothedGeometry {
  glm::dvec3 wrist_m{0.0};
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;  // in (-180, 180]
};
// s_k = (1 - rho) q_k + rho s_{k-1} on the wrist, the views' yaw and pitch
// and the in-plane rotation (angles the shorter way round), s_0 = q_0.
std::vector<SmoothedGeometry> SmoothGeometry(const std::vector<glm::dvec3>& wrist,
                                             const std::vector<ViewGeometry>& views,
                                             const std::vector<double>& roll_deg,
                                             double rho);

}  // namespace sleight
