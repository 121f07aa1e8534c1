// What `sleight fit` runs (section 8 of the paper: the user's hand measured
// once from a photo): a user profile folder from one photo of the open hand,
// or one frame of a video, with the fit's overlay, the photo's mask and an
// optional report. The Python module's fit_photo runs it too, and the demo
// writes its profile folder with WriteProfileFolder.
#pragma once

#include <string>
#include <vector>

#include "fit/photo_fit.h"
#include "models/hand_rig.h"
#include "util/json_file.h"

namespace sleight {

struct FitPipelineOptions {
  std::string photo;   // a photo; a video with `frame` >= 0
  int frame = -1;      // the video's frame to fit, 0 the first (-1: `photo` is a photo)
  std::string out;     // the profile folder: an existing folder or a new one
  std::string report;  // the report as JSON ("" none)
  std::string library_path;  // a pose library file added to the built-in one ("" none)
  // The hand fitted; nullptr: both default rigs, the one that fits better kept.
  const HandRig* rig = nullptr;
  FitProfileOptions profile;  // its rig and library are set by RunFitPipeline
  // OptionError naming the field: "out: ...", "report: ...", the fit's and the
  // texture's own fields.
  void Check() const;
};

struct FitPipelineSummary {
  FitProfileResult result;
  std::string
      photo;  // the photo fitted, as the report names it (out/photo.png for a frame)
  std::string out;
  bool either_hand = false;  // both hands fitted (no rig given)
  double other_iou = 0;      // then: the other hand's IoU
  // "hand: right (IoU 0.934; as the other hand 0.871)" (with either_hand),
  // the fit's summary and "wrote OUT (...)", a line each.
  std::vector<std::string> Lines() const;
  Json ToJson() const;  // the report file
};

// Checks every input before the fit (an unknown start, an unwritable
// folder, a video shorter than `frame`), then fits and writes the folder;
// a failed fit leaves no folder and changes no earlier photo. `progress`
// sees the evaluations (of both hands in turn, without a rig).
FitPipelineSummary RunFitPipeline(FitPipelineOptions options,
                                  const FitProgress& progress = nullptr);

// The profile folder of a fit: profile.json, texture.png, the fit's
// overlay.png and the photo's mask.png.
void WriteProfileFolder(const FitProfileResult& result, const std::string& dir);

// Frame `index` of `video` as the image `path`; OptionError naming `frame`
// if the video is shorter.
std::string ExtractVideoFrame(const std::string& video, int index,
                              const std::string& path);

}  // namespace sleight
