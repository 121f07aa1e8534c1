// Fitting speed and accuracy on rendered photos with known truth: the fit
// issue's acceptance figures (IoU, scale and finger-length errors). Each
// photo is fitted twice in the same run, silhouettes rasterised on the CPU
// (the default) and drawn with OpenGL, so that their ratio is measured.
#pragma once

#include <vector>

namespace sleight {

struct FitBenchRecord {
  unsigned seed;
  bool cpu_silhouettes;  // the fit's silhouette path (FitOptions)
  double seconds;
  double iou;               // fitted silhouette vs the true one
  double scale_error;       // fitted / true - 1
  double max_finger_error;  // worst finger, fitted / true - 1, absolute
  bool ok() const;          // IoU >= 0.95, scale within 5%, fingers within 8%
};

struct FitBenchOptions {
  int photos = 10;
  unsigned first_seed = 100;
  bool compare_opengl = true;  // also fit each photo with OpenGL's silhouettes
  void Check() const;
};

std::vector<FitBenchRecord> RunFitBench(const FitBenchOptions& options);

}  // namespace sleight
