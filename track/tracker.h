// The tracker (paper, sections 2, 3 and 6): per frame, the hand region, its
// feature and the database's nearest view; over the sequence, the frame
// decisions (unfamiliar, ambiguous views, the majority filter, the minimum
// transition), interpolation of the configuration between familiar frames
// through the planned key configurations, and the four easy parameters
// (in-plane position, depth, in-plane rotation) plus the out-of-plane angles
// from the matched view, exponentially smoothed.
//
// Frames: the output poses are in the video camera's frame (the camera at
// the origin looking down -Z, +Y up), a pinhole camera with the options'
// vertical field of view: render them with cam_from_world = identity.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "models/collision.h"
#include "models/pose_library.h"
#include "models/transitions.h"
#include "render/camera.h"
#include "render/landmarks.h"
#include "track/hand_regions.h"
#include "track/model.h"
#include "track/refine.h"
#include "track/track.h"
#include "util/json_file.h"

namespace sleight {

struct SmoothedGeometry;  // tracker_stages.h

// Where a familiar frame's finger angles come from: kLetter, the library's
// configuration of the recognised letter (as in the paper); kSample, the
// matched database sample's own, perturbed, angles.
enum class FingerConfiguration { kLetter, kSample };
// "letter" or "sample" (as on the command line and in track.json);
// OptionError naming `configuration` and the choices otherwise.
FingerConfiguration ParseFingerConfiguration(const std::string& name);
const char* FingerConfigurationName(FingerConfiguration configuration);

struct TrackerOptions {
  RegionOptions regions;
  double familiar_scale = 1.0;  // multiplies the model's familiar distance
                                // (TrainOptions::familiar_factor sets it)
  int majority_window =
      15;         // section 6: a letter needs an absolute majority in this window
  int f_min = 4;  // section 3: every transition takes at least this many frames
  double smoothing = 0.5;  // section 6: s_k = (1 - rho) q_k + rho s_{k-1} (0: none)
  // Section 2.1's rho for in-plane rotation, from the database view's axis
  // ratio: 0 at or below `rotation_ratio_low`, 1 at or above `..._high`.
  double rotation_ratio_low = 1.15, rotation_ratio_high = 1.8;
  double vertical_fov_deg = kDefaultVerticalFovDeg;  // the video camera's
  // The finger angles of a familiar frame: the library's configuration of
  // the recognised letter (as in the paper) or the matched database sample's own.
  FingerConfiguration configuration = FingerConfiguration::kLetter;
  // The hand, not other skin (issue 14). Faces are looked for every
  // `face_interval` frames and their skin erased (fit/face_detector.h);
  // each frame keeps up to `candidates` regions, and the sequence takes the
  // path through them that looks most like a hand and moves least
  // (SelectHandRegions).
  bool erase_faces = true;
  int face_interval = 5;
  int candidates = 3;
  // The path's cost per frame: the match distance in units of the
  // unfamiliar threshold (section 2: "regions that are not hands are
  // unlikely to be consistently recognized as hands"), plus
  // `area_weight` * ln(largest area / area), plus `continuity_weight` *
  // the jump from the previous frame's region (centre distance in its
  // radii plus |ln| of the radius ratio).
  double area_weight = 0.5;
  double continuity_weight = 1.0;
  // Back views from a database of palm views (issue 14, item 2): each
  // region is matched as it is and mirrored (MirroredFeature), and the
  // nearer answer kept; a mirrored match is the sample's view turned 180
  // degrees about the camera's vertical axis, the other side of the hand.
  // Unset: MirrorsViews decides.
  std::optional<bool> mirror_views;
  // Each frame's pose refined against its region's silhouette after the
  // sequence is solved (track/refine.h); off by default.
  RefineOptions refine;
  void Check() const;  // OptionError naming the option
};

// Whether the tracker matches regions mirrored: as `options` ask, else
// wherever refinement does not decide the side over a window of frames
// (no refinement, RefineOptions::decide_side off or side_window 1, or a
// `streaming` tracker, which refines each frame alone). Chosen on
// open-close-rotate (README, "Palm or back"): there the mirror gains in
// every database; where the window decides, it measured no better. A
// Tracker resolves an unset option as batch tracking (streaming false).
bool MirrorsViews(const TrackerOptions& options, bool streaming);

// One region of a frame that may be the hand, with its nearest view.
struct RegionCandidate {
  Circle circle;  // input pixels
  Ellipse ellipse;
  double area_px = 0;
  Prediction match;
  bool mirrored = false;  // matched as its mirror image (TrackerOptions::mirror_views)
  RegionSilhouette silhouette;  // kept only when the tracker refines poses
  // The configurations (finger angles) of the RefineOptions::alternates
  // labels other than the match's whose nearest views lie nearest, nearest
  // first: each its nearest view's pose. Only when refining.
  std::vector<HandPose> alternates;
};

// What one frame gives on its own.
struct FrameObservation {
  bool found = false;
  Circle circle;  // input pixels
  Ellipse ellipse;
  double area_px = 0;
  Prediction match;       // valid if found
  bool mirrored = false;  // the match is of the mirrored region
  // Every region kept, largest first; the fields above are one of them
  // (the largest until SelectHandRegions chooses).
  std::vector<RegionCandidate> candidates;
  int chosen = 0;
  int faces = 0;  // faces erased from this frame's skin
  void Choose(int candidate);
};

// Chooses each frame's region among its candidates (Viterbi over the
// sequence, the costs of TrackerOptions); frames without a region break
// the path. `familiar_distance` is the model's unfamiliar threshold.
void SelectHandRegions(std::vector<FrameObservation>* frames, double familiar_distance,
                       const TrackerOptions& options);

class Tracker {
 public:
  // Keeps references to the model, library and checker.
  Tracker(const TrackModel& model, const PoseLibrary& library,
          const CollisionChecker& checker, const SkinColorModel& skin,
          const TrackerOptions& options = {});

  // The per-frame work (hundreds of frames a second). `faces`: found in
  // this frame or a recent one (DetectFaces), whose skin is left out.
  FrameObservation Observe(const Image8& rgb,
                           const std::vector<FaceBox>& faces = {}) const;
  // Faces in a frame (none if options().erase_faces is off): some tens of
  // milliseconds, so a video looks every options().face_interval frames.
  std::vector<FaceBox> DetectFaces(const Image8& rgb) const;
  const HandRegionFinder& finder() const { return finder_; }
  const CollisionChecker& checker() const {
    return checker_;
  }  // the rig and shape tracked
  // The sequence-level decisions and interpolation over buffered frames
  // (the paper accepts the latency, section 3), in the stages of
  // tracker_stages.h. The track's camera is VideoCamera(width, height,
  // options().vertical_fov_deg), its hand the checker's rig's.
  Track Solve(const std::vector<FrameObservation>& frames, int width, int height,
              double fps) const;

  const TrackerOptions& options() const { return options_; }

 private:
  // The silhouette networks' log-probabilities of each region (one call for
  // the frame), or none if the model has no networks.
  // Each region mirrored left to right where `mirrored` says so.
  std::vector<std::vector<float>> NetworksOf(
      const std::vector<HandRegion>& regions,
      const std::vector<std::vector<float>>& features,
      const std::vector<char>& mirrored) const;
  // The nearest neighbour's match of a region's feature, or of its mirror
  // image where that is nearer (mirror_views_); `mirrored` says which.
  Prediction NearerSide(const std::vector<float>& feature, bool* mirrored) const;
  // RegionCandidate::alternates of a region whose (side's) feature is
  // `feature`, matched to `label`.
  std::vector<HandPose> Alternates(const std::vector<float>& feature, int label) const;
  static RegionOptions WithCandidates(const TrackerOptions& options);
  const TransitionPlan& Plan(int from, int to) const;
  // Frame k of the track from its stages' results (tracker_stages.h).
  TrackFrame MakeFrame(int k, const FrameObservation& frame, int raw, int letter,
                       const HandPose& configuration, const SmoothedGeometry& geometry,
                       const Intrinsics& camera) const;

  const TrackModel& model_;
  const PoseLibrary& library_;
  const CollisionChecker& checker_;
  TrackerOptions options_;
  HandRegionFinder finder_;
  const FaceDetector* faces_ = nullptr;
  double familiar_distance_;
  bool mirror_views_;               // MirrorsViews of the options
  mutable std::mutex plans_mutex_;  // Solve may run on several threads
  mutable std::map<std::pair<int, int>, TransitionPlan> plans_;
};

// Live tracking (issue 14 item 6): observations in, one at a time; each
// frame out as soon as its decision is final. The majority filter looks
// majority_window / 2 frames ahead and the minimum transition f_min more,
// so frame k is final once frame k + latency() has been observed. It is
// then solved (Tracker::Solve) over the `history` frames before it and
// the latency's after. Letters equal the whole video's; poses do too,
// except inside an unfamiliar run longer than the latency, whose far end
// is not seen yet: the stream holds the last familiar configuration there.
class StreamingSolver {
 public:
  StreamingSolver(const Tracker& tracker, int width, int height, double fps,
                  int history = 60);
  int latency() const { return latency_; }
  // The next frame's observation; returns the frames that became final
  // (none while the first latency() frames come in, then one a frame).
  std::vector<TrackFrame> Add(FrameObservation observation);
  // At the end of the input: every frame not yet final.
  std::vector<TrackFrame> Finish();
  // Everything emitted so far, as a track (labels, camera, hand).
  const Track& track() const { return track_; }

 private:
  TrackFrame Finalize(long k);
  const Tracker& tracker_;
  std::unique_ptr<PoseRefiner>
      refiner_;  // made on the first frame refined, on the caller's thread
  int width_, height_;
  double fps_;
  int history_, latency_;
  std::vector<FrameObservation> window_;  // frames first_ .. first_ + size - 1
  long first_ = 0, next_ = 0;  // the window's first frame; the next frame to emit
  Track track_;
};

// A video (any VideoSource: a camera too) tracked live: `emit` gets each
// frame as soon as it is final, in order; returns the whole track at the
// end. FileError as TrackVideoFile; a source that breaks mid-way (a frame
// of another size, a file cut short) has every frame read so far emitted
// before its FileError.
Track TrackVideoStream(
    const Tracker& tracker, const std::string& path,
    const std::function<void(const Track& track, const TrackFrame& frame)>& emit,
    double* observe_seconds = nullptr);

// Reads every frame of a video, looks for faces every face_interval frames,
// observes each frame and solves the sequence: what `sleight track` and
// the demo do. FileError for a video that cannot be
// decoded or has no hand in any frame. `per_frame` (optional) is called
// after each frame, `observe_seconds` (optional) gets the time spent
// observing, decoding excluded. With options().refine on, each frame's pose
// is then refined against its silhouette (RefineTrack), summed up in
// `refined` (optional).
Track TrackVideoFile(
    const Tracker& tracker, const std::string& path,
    const std::function<void(long frames, long expected)>& per_frame = nullptr,
    double* observe_seconds = nullptr, RefineSummary* refined = nullptr,
    const RefineProgress& refine_progress = nullptr);

// A contact sheet of `tiles` evenly spaced frames of the video with the hand
// regions drawn on them (DrawRegions) and each frame's letter: what the
// skin detector and the forearm cut found.
Image8 RegionSheet(const std::string& video, const Tracker& tracker, const Track& track,
                   int tiles);

// A label file: one line per frame, a letter or "-" for none.
std::vector<std::string> ReadLabels(const std::string& path);
// The same for text in memory; `source` names it in errors.
std::vector<std::string> ParseLabels(std::string text, const std::string& source);
// Fails, naming `source` and the line, on a label that is not in `known`
// (the model's labels; case matters, so "A" is not "a"). Empty `known`: no check.
void CheckLabelsKnown(const std::vector<std::string>& labels,
                      const std::vector<std::string>& known, const std::string& source);

// The paper's figure 7 lines and the accuracy of the filtered letters
// against the desired ones.
struct LabelComparison {
  std::string desired, raw, filtered;  // one character per frame, '-' for none
  long labelled = 0;                   // frames the tracker gave a letter
  long correct =
      0;  // ... that were right (a transition frame: either neighbouring letter)
  long desired_letters = 0,
       recovered = 0;  // frames with a desired letter, and those given it
  double accuracy() const { return labelled ? double(correct) / labelled : 0; }
  double recall() const {
    return desired_letters ? double(recovered) / desired_letters : 0;
  }
};
LabelComparison CompareLabels(const Track& track,
                              const std::vector<std::string>& desired);

// Errors against the true poses of every frame (a rendered sequence's truth,
// in the same camera frame).
struct PoseComparison {
  double joint_rms_deg = 0;  // over all frames and the 20 angles
  std::vector<double> frame_joint_rms_deg;
  double wrist_mm = 0;     // mean distance in the image plane (x, y)
  double depth_error = 0;  // mean |z / z_true - 1|
};
PoseComparison ComparePoses(const Track& track, const std::vector<HandPose>& truth);

}  // namespace sleight
