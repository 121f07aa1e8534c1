// The profile fit (section 8) on every photo of one class in a photo
// folder (eval/photo_index.h): the IoU of each fitted silhouette with the
// photo's mask, and their median and worst. What `sleight eval fit` runs.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "fit/photo_fit.h"
#include "util/json_file.h"

namespace sleight {

struct FitEvalOptions {
  std::string data;         // the folder with index.csv
  std::string label = "5";  // the class fitted (the open hand)
  int limit = 0;            // at most this many photos, in the index's order (0: all)
  FitProfileOptions fit;    // rig and library required
  void Check() const;       // OptionError naming the field
};

struct FitEvalSummary {
  std::string label;
  FitOptions fit;  // as fitted
  std::vector<double>
      ious;  // per photo, in order; 0 for a photo that could not be fitted
  double median_iou = 0, worst_iou = 0, best_iou = 0;
  std::map<std::string, double> median_iou_per_person;  // the index's person column
  double seconds_per_photo = 0;                         // of the fits
  Json results = Json::array();  // per photo: path, person, lighting, iou, seconds,
                                 // evaluations (or error)
  // "N photos of class L: median IoU M, worst W, best B, S s per photo",
  // then "  PERSON: median IoU M (N photos)" per person.
  std::string Report() const;
  Json ToJson() const;  // the report file
};

// FileError naming a missing or bad index; OptionError naming `label` if
// the index has no photo of it. A photo that cannot be fitted (no hand, a
// bad file) scores 0, with its error in the results.
FitEvalSummary EvaluateFit(const FitEvalOptions& options);

}  // namespace sleight
