// A database as a machine-learning dataset (the issue on other people's
// pipelines): every sample's images as PNG, its named parameters, its
// camera and MediaPipe's 21 keypoints in 2D and 3D with their visibility,
// as a folder of PNG + JSON, COCO keypoint JSON, or WebDataset tar shards.
//
// Layout of OUT (one part per database chunk, samples keyed by their
// 9-digit index in the database):
//   dataset.json                     what the dataset holds (below)
//   folder: part-NNNNNN/KEY.json, KEY.grey.png, KEY.mask.png
//           [KEY.rgb.png] [KEY.depth.png] [KEY.labels.png]
//   coco:   the same images, no per-sample JSON; annotations.json (all
//           samples) and part-NNNNNN/annotations.json (that part's)
//   wds:    part-NNNNNN.tar holding the folder layout's files of the part
//
// Frames: the camera frame is OpenCV's (x right, y down, z forward, metres),
// so a keypoint X projects to K X / X.z; pixel (i, j) covers [i, i+1) x
// [j, j+1) from the top-left corner. (track.json's camera_m is the
// renderer's frame, y up and z backward: flip y and z.)
#pragma once

#include <array>
#include <functional>
#include <string>

#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "render/landmarks.h"
#include "synth/database.h"
#include "util/image.h"
#include "util/json_file.h"

namespace sleight {

enum class DatasetFormat { kFolder, kCoco, kWebDataset };
// "folder", "coco", "wds"; OptionError naming --format otherwise.
DatasetFormat ParseDatasetFormat(const std::string& name);
const char* DatasetFormatName(DatasetFormat format);

struct DatasetExportOptions {
  DatasetFormat format = DatasetFormat::kFolder;
  // Rendered again from each sample's parameters: colour with the profile's
  // texture and the sample's camera degradations, depth (16-bit PNG,
  // kDepthUnitM a unit, 0 off the hand) and part labels (models/joints.h,
  // 0 off the hand). The grey image and the mask are the database's own.
  bool rgb = false, depth = false, labels = false;
  int threads = 0;     // render threads, 0: one per core
  int batch = 256;     // samples rendered and held in memory at a time
  void Check() const;  // OptionError naming the option
};

constexpr double kDepthUnitM = 1e-4;  // 0.1 mm: up to 6.5 m in 16 bits

// A keypoint counts as visible when it is in the frame and no surface of
// the hand lies in front of it by more than its depth inside the hand
// (times the hand's scale and thickness): measured on the rig, the wrist,
// the thumb's base and the knuckles sit 14-26 mm under the skin facing the
// camera, the finger joints and tips 5-12 mm; a joint hidden by another
// part of the hand lies 28 mm or more behind it.
constexpr double kDeepKeypointM = 0.030;     // wrist, thumb CMC, the fingers' MCPs
constexpr double kShallowKeypointM = 0.016;  // the rest

// Each keypoint's COCO flag from a depth render of the same view: 2 in the
// frame and not hidden by the hand, 1 hidden, 0 out of the frame.
std::array<int, kNumLandmarks> KeypointVisibility(const HandLandmarks& landmarks,
                                                  const ImageF& depth,
                                                  const HandShape& shape);

struct DatasetExportSummary {
  long samples = 0;
  int parts = 0;
  int parts_kept = 0;  // complete parts found from an interrupted run
  double seconds = 0;
  double samples_per_s = 0;  // of the parts written by this run
};

using DatasetProgress = std::function<void(long done, long total)>;

// Exports the database in `db_dir` into `out_dir`, which must not exist:
// the parts go to `out_dir.partial/` first, each complete part renamed into
// place, and the folder is renamed to out_dir when every part and
// dataset.json are written. A run that was interrupted resumes from its
// complete parts (same database and options; a FileError otherwise).
// `texture` is the profile's texture, needed for rgb and checked against
// the one the database was rendered with; `rig` must be of the database's
// hand. Bad options, a missing texture or an existing out_dir fail before
// any sample is read.
DatasetExportSummary ExportDataset(const HandRig& rig, const std::string& db_dir,
                                   const Image8* texture,
                                   const DatasetExportOptions& options,
                                   const std::string& out_dir,
                                   const DatasetProgress& progress = nullptr);

// The hand (generator.profile.hand, HandOfGenerator) a database was
// rendered with; right if its manifest does not say. FileError naming the
// manifest for another word there.
Side DatabaseHand(const DatabaseManifest& manifest, const std::string& db_dir);
Side DatabaseHand(const std::string& db_dir);

// COCO's run-length encoding of a mask ({"size": [h, w], "counts": [...]}:
// alternating runs of 0 and 1 in column-major order, starting with 0s).
Json MaskRleJson(const Image8& mask);

}  // namespace sleight
