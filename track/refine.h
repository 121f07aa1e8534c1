// Per-frame refinement of the tracked pose against the frame's own
// silhouette: the paper's analysis by synthesis (section 8, the fit)
// applied to every frame, starting from what classification and
// interpolation gave (sections 2-3). The wrist's placement and turn, each
// finger's flexion, the fingers' spread and each one's own abduction, and
// the thumb's flexion and abduction move so that the rendered silhouette
// overlaps the region the frame was classified from; a weak prior holds them
// near the tracked pose where the silhouette cannot tell.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "util/image.h"

namespace sleight {

struct HandPose;
struct Track;
struct FrameObservation;

// A hand region's mask, reduced, with where its pixels lie in the frame.
struct RegionSilhouette {
  Image8 mask;  // 255 hand, 0 not; the region's box with a margin
  Image8 grey;  // the frame's luminance over the same pixels (empty if not given)
  double x0 = 0, y0 = 0;  // the frame pixel at the mask's top-left corner
  double scale = 1;       // mask pixels per frame pixel
  bool empty() const { return mask.empty(); }
};

// The region's mask (its box at the working resolution, `work_scale` work
// pixels per frame pixel, corner at work pixel (work_x, work_y)), padded
// by `margin` of its larger side on every side and reduced so that its
// longer side is at most `side` pixels. `work_grey` (optional), the box's
// luminance at the mask's size, is reduced with it.
RegionSilhouette MakeRegionSilhouette(const Image8& work_mask, int work_x, int work_y,
                                      double work_scale, int side, double margin = 0.25,
                                      const Image8* work_grey = nullptr);

struct RefineOptions {
  bool enabled = false;
  int side = 96;                // the longer side the silhouettes are compared at, pixels
  int wrist_evaluations = 120;  // first stage: the wrist's six parameters alone
  int full_evaluations =
      240;  // second stage: the wrist, the fingers (flexion, spread) and the thumb
  // Third stage: the four fingers' flexions and the index, ring and little
  // fingers' own abductions.
  int finger_evaluations = 80;
  double edge_weight = 1.0;  // the disagreeing pixels' mean distance, against 1 - IoU
  // Pulls the parameters toward the tracked pose: per 30 degrees (and per
  // 20% of depth, per 2 cm in the image plane), mean of the squares.
  double prior_weight = 0.02;
  double max_turn_deg = 40;  // roll, yaw and pitch, either way from the tracked pose
  double max_flex_deg = 70;  // each finger's flexion, either way (then the joint limits)
  // The fingers' spread (index, ring and 1.5 times that for the little
  // finger, away from the middle one) moves within 20 degrees either way,
  // the index, ring and little fingers each within 15 more on their own
  // (session 25), and the thumb's abduction within 40: chosen on
  // open-close-rotate.mp4 over three databases (README).
  // Palm or back (issue 14): each frame is refined also from its pose
  // turned about the hand's long axis (yaw + 180 degrees, the other side
  // to the camera), and the turned result kept where its silhouette cost is
  // lower by more than `side_margin`, the two costs' difference averaged
  // over the `side_window` frames around it first (RefineTrack). Twice the
  // refinement's time. A stream (RefineFrame) cannot wait for the window's
  // later frames: it keeps the tracked side unless `side_window` is 1. The
  // window and margin were chosen on open-close-rotate.mp4 (README).
  bool decide_side = true;
  double side_margin = 0;
  int side_window = 21;
  // The shading cue: the evidence also counts, times `shading_weight`, how
  // much better the frame's luminance inside its region correlates with the
  // tracked side's render than with the turned one's (normalised
  // cross-correlation; the hand drawn with `appearance`: the profile's
  // texture where the demo sets it). 0: the silhouette alone.
  double shading_weight = 0;
  // Passes in which each frame is refined again from its neighbours'
  // refined poses, keeping whichever silhouette cost is lowest
  // (RefineTrack: a sweep forward and one backward, each frame from the
  // pose the sweep left on the frame before): the hand moves little
  // between frames, so a frame that classification got wrong can take its
  // neighbour's pose, as PatchMatch propagates good guesses. Each pass
  // costs about what the side decision does. Chosen on
  // open-close-rotate.mp4 (README). A stream (RefineFrame) refines each
  // frame from the frame before's pose instead, once, when this is above 0.
  int neighbour_passes = 2;
  // After refinement each frame's 21 keypoints (pixels and metres) are the
  // per-coordinate median of the refined keypoints of the consecutive
  // frames around it, this many (odd; 1: none), as MediaPipe smooths its
  // own landmarks over time: one frame's outline leaves a finger a little
  // off, and the frames about it are off the other way. The pose is left
  // as refined. Chosen on open-close-rotate.mp4 (README); a stream
  // (RefineFrame) cannot wait for the later frames and is not smoothed.
  int keypoint_window = 5;
  // Each frame is refined also from the fingers of this many other
  // configurations, the labels whose nearest database views lie next
  // nearest its region (Tracker keeps them in RegionCandidate::alternates),
  // on both sides where the side is decided, and keeps the lowest
  // silhouette cost of each side: a frame the classifier got wrong can
  // still find its configuration. Each one costs what the frame's own
  // refinement does. 0: the tracked pose alone.
  int alternates = 0;
  Appearance appearance;
  int threads = 0;     // 0: one per core
  void Check() const;  // OptionError naming the field
};

struct RefineSummary {
  int frames = 0;  // refined
  double mean_iou_before = 0, mean_iou_after = 0;
  long evaluations = 0;
  double seconds = 0;
  std::string OneLine() const;
};

// Refines one pose (in the camera's frame, the camera at the origin looking
// down -Z: the tracker's) against `target` as seen by a pinhole camera of
// the frame's `frame_camera` intrinsics. Bound to the calling thread (it
// owns a Renderer). The rig must outlive it.
class PoseRefiner {
 public:
  PoseRefiner(const HandRig& rig, const HandShape& shape, const RefineOptions& options);
  ~PoseRefiner();
  // The refined pose; `iou_before`/`iou_after` (optional) the silhouettes'.
  // `cost_after` (optional): the refined pose's silhouette cost, the prior left out.
  HandPose Refine(const HandPose& start, const RegionSilhouette& target,
                  const Intrinsics& frame_camera, double* iou_before = nullptr,
                  double* iou_after = nullptr, int* evaluations = nullptr,
                  double* cost_after = nullptr);
  const HandRig& rig() const { return rig_; }
  const HandShape& shape() const { return shape_; }
  const RefineOptions& options() const { return options_; }
  // The normalised cross-correlation of `target`'s grey with the hand's
  // luminance rendered in `pose`, over the pixels both cover (0 without a
  // grey or with fewer than 16 such pixels).
  double Shading(const HandPose& pose, const RegionSilhouette& target,
                 const Intrinsics& frame_camera);

 private:
  const HandRig& rig_;
  HandShape shape_;
  RefineOptions options_;
  std::unique_ptr<Renderer> renderer_;
};

// The tracked pose turned about the hand's long axis: yaw + 180 degrees,
// within [-180, 180).
HandPose TurnedPose(const HandPose& pose);

// Refines one tracked frame against the silhouette of its chosen region in
// `observation` (nothing if it has none) and recomputes its keypoints and
// side (with decide_side and a side_window of 1, from both starts:
// TrackFrame::side_evidence); false if there was nothing to refine.
struct TrackFrame;
// `previous` (optional): the frame before's refined pose, which a stream
// has; with neighbour_passes above 0 the frame is refined from it too and
// keeps whichever silhouette cost is lower (a stream's one pass forward).
bool RefineFrame(PoseRefiner& refiner, const FrameObservation& observation,
                 const Intrinsics& frame_camera, TrackFrame* frame,
                 double* iou_before = nullptr, double* iou_after = nullptr,
                 int* evaluations = nullptr, const HandPose* previous = nullptr);

// Told as refinement goes: `done` of `total` frame refinements (each
// frame's own, then each sweep's visit to it). Calls do not overlap.
using RefineProgress = std::function<void(long done, long total)>;

// RefineOptions::keypoint_window on a track: each found frame's keypoints
// become the per-coordinate median of those of the consecutive found frames
// within `window` / 2 of it (fewer at the ends and beside a frame without a
// hand). The poses and the frames without a hand are left as they are.
void SmoothKeypoints(int window, Track* track);

// Refines every frame of `track` that has a hand and whose chosen region's
// silhouette `observations` kept (Tracker keeps them when refinement is
// on), on options.threads threads, and recomputes the frames' keypoints
// (then SmoothKeypoints with options.keypoint_window).
// Deterministic: the same for any number of threads.
RefineSummary RefineTrack(const HandRig& rig, const HandShape& shape,
                          const std::vector<FrameObservation>& observations,
                          const RefineOptions& options, Track* track,
                          const RefineProgress& progress = nullptr);

}  // namespace sleight
