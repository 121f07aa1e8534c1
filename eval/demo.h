// What `sleight demo` runs, the whole pipeline of the paper: a profile
// fitted to a photo of the open hand (section 8, figure 9), a training
// database rendered with it (section 8), the tracker's model (sections 4,
// 5), a video tracked (sections 2, 3 and 6) and animated beside its
// input, and a one-page report. Without a video, on a rendered photo and a
// rendered word with known truth (the paper's figure 7 and the joint-angle error);
// with one, fitted to its `frame` (or to `photo`).
#pragma once

#include <functional>
#include <string>

#include "fit/hand_fitter.h"
#include "models/hand_rig.h"
#include "track/silhouette_net.h"
#include "track/tracker.h"

namespace sleight {

struct DemoOptions {
  std::string out_dir = "demo-out";
  int threads = 0;    // render threads (0: one per core)
  unsigned seed = 1;  // the made-up hand's and the database's; the word's is seed + 1000
  std::string photo, video, word = "today";
  int frame = 0;  // with a video and no photo: the frame the profile is fitted to
  int per_view = 8;
  std::string
      letters;  // the database's configurations, comma-separated; "" for the default
  bool back_views = false;  // the database also from behind (SynthOptions::back_views)
  // The built-in letter forms too (SynthOptions::builtin_forms). Off: the
  // demo's word is rendered from the library's own letters, which the forms
  // only blur, and on a video they cost open-close-rotate's PCK 3 points
  // (0.804 to 0.774, session 29).
  bool builtin_forms = false;
  bool sheets = true;  // the renderer's contact sheets too
  // On the user's video, each frame's pose refined against its silhouette
  // (TrackerOptions::refine, whose own `enabled` the demo sets from this):
  // chosen on open-close-rotate.mp4 (README).
  bool refine_video = true;
  TrackerOptions tracker;
  FitOptions fit;  // the profile's fit (its seed stays FitOptions' own)
  // Silhouette networks trained with the model (TrainOptions::nets); none by
  // default.
  SilhouetteNetOptions nets;
  // Each step's line ("fit PHOTO: ...", "synth: ...", "track: ...") as it
  // is done; nullptr: none.
  std::function<void(const std::string& line)> log;
  void Check() const;  // OptionError naming the field (per_view, frame, word, tracker's)

  // The database's configurations for a video of the user's, which is not
  // fingerspelling: open, half-closed and closed hands. Chosen on
  // open-close-rotate.mp4 over the "motion" set, which measured worse on
  // both shared videos (README).
  static constexpr const char* kVideoConfigurations = "video";
};

struct DemoSummary {
  std::string out_dir, photo, video;  // the photo fitted and the video tracked
  std::string track_path, report_path;
  Side hand = Side::kRight;
  std::string fit;  // the fit's one line
  long database_samples = 0;
  long frames = 0, frames_with_hand = 0, familiar_frames = 0;
  double track_fps = 0;  // decoding excluded
  std::string refine;    // the refinement's one line ("" if not refined)
  bool truth = false;    // the rendered word: the two figures below are set
  double accuracy = 0, joint_rms_deg = 0;
  // "demo: N frames, hand in H, familiar F[; accuracy A, joint angles RMS R degrees];
  // wrote REPORT".
  std::string OneLine() const;
};

// Runs the demo into options.out_dir (made if missing; its db/ made anew).
// FileError naming a bad photo or video, before any long work.
DemoSummary RunDemoPipeline(const DemoOptions& options);

}  // namespace sleight
