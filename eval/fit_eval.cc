#include "eval/fit_eval.h"

#include <algorithm>
#include <cstdio>

#include "eval/photo_index.h"
#include "util/error.h"
#include "util/progress.h"

namespace sleight {

void FitEvalOptions::Check() const {
  if (data.empty()) throw OptionError("data", "the folder with index.csv is required");
  if (limit < 0) throw OptionError("limit", "must be >= 0");
  if (fit.rig == nullptr || fit.library == nullptr)
    throw OptionError("fit: the rig and the pose library are required");
}

std::string FitEvalSummary::OneLine() const {
  char line[256];
  std::snprintf(
      line, sizeof line,
      "%zu photos of class %s: median IoU %.3f, worst %.3f, best %.3f, %.2f s per photo",
      ious.size(), label.c_str(), median_iou, worst_iou, best_iou, seconds_per_photo);
  return line;
}

Json FitEvalSummary::ToJson() const {
  return Json{{"class", label},
              {"photos", int(ious.size())},
              {"median_iou", median_iou},
              {"worst_iou", worst_iou},
              {"seconds_per_photo", seconds_per_photo},
              {"results", results}};
}

FitEvalSummary EvaluateFit(const FitEvalOptions& o) {
  o.Check();
  std::vector<PhotoIndexRow> rows;
  for (const PhotoIndexRow& row : ReadPhotoIndex(o.data))
    if (row.label == o.label) rows.push_back(row);
  if (rows.empty())
    throw OptionError("label", "no photos of class '" + o.label + "' in " + o.data);
  if (o.limit > 0 && int(rows.size()) > o.limit) rows.resize(o.limit);
  FitEvalSummary s;
  s.label = o.label;
  Progress bar("eval fit", long(rows.size()));
  double seconds = 0;
  for (const PhotoIndexRow& row : rows) {
    Json item = {{"path", row.path}, {"person", row.person}, {"lighting", row.lighting}};
    try {
      const FitProfileResult r = FitProfileFromPhoto(row.path, o.fit);
      s.ious.push_back(r.fit.summary.photo_iou);
      seconds += r.fit.summary.seconds;
      item["iou"] = r.fit.summary.photo_iou;
      item["seconds"] = r.fit.summary.seconds;
      item["evaluations"] = r.fit.summary.evaluations;
    } catch (const FileError& e) {
      s.ious.push_back(0);
      item["iou"] = 0;
      item["error"] = e.what();
    }
    s.results.push_back(item);
    bar.Add();
  }
  bar.Finish();
  std::vector<double> sorted = s.ious;
  std::sort(sorted.begin(), sorted.end());
  s.median_iou = sorted[sorted.size() / 2];
  s.worst_iou = sorted.front();
  s.best_iou = sorted.back();
  s.seconds_per_photo = seconds / sorted.size();
  return s;
}

}  // namespace sleight
