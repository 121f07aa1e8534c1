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
  fit.fit.Check();
}

std::string FitEvalSummary::Report() const {
  char line[256];
  std::snprintf(
      line, sizeof line,
      "%zu photos of class %s: median IoU %.3f, worst %.3f, best %.3f, %.2f s per photo",
      ious.size(), label.c_str(), median_iou, worst_iou, best_iou, seconds_per_photo);
  std::string report = line;
  for (const auto& [person, median] : median_iou_per_person) {
    int photos = 0;
    for (const Json& r : results) photos += r["person"] == person;
    std::snprintf(line, sizeof line, "\n  %s: median IoU %.3f (%d photos)",
                  person.c_str(), median, photos);
    report += line;
  }
  return report;
}

namespace {

// The upper median, as the summary has always reported it.
double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

}  // namespace

Json FitEvalSummary::ToJson() const {
  return Json{{"class", label},
              {"photos", int(ious.size())},
              {"resolutions", fit.resolutions},
              {"restarts", fit.restarts},
              {"max_evaluations", fit.max_evaluations},
              {"median_iou", median_iou},
              {"worst_iou", worst_iou},
              {"best_iou", best_iou},
              {"median_iou_per_person", median_iou_per_person},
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
  s.fit = o.fit.fit;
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
  s.median_iou = Median(s.ious);
  s.worst_iou = *std::min_element(s.ious.begin(), s.ious.end());
  s.best_iou = *std::max_element(s.ious.begin(), s.ious.end());
  s.seconds_per_photo = seconds / s.ious.size();
  std::map<std::string, std::vector<double>> per_person;
  for (size_t i = 0; i < rows.size(); ++i)
    per_person[rows[i].person].push_back(s.ious[i]);
  for (const auto& [person, ious] : per_person)
    s.median_iou_per_person[person] = Median(ious);
  return s;
}

}  // namespace sleight
