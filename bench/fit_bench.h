// Fitting speed and accuracy on rendered photos with known truth: the fit
// issue's acceptance figures (IoU, scale and finger-length errors).
#pragma once

#include <vector>

namespace sleight {

struct FitBenchRecord {
  unsigned seed;
  double seconds;
  double iou;                 // fitted silhouette vs the true one
  double scale_error;         // fitted / true - 1
  double max_finger_error;    // worst finger, fitted / true - 1, absolute
  bool ok() const;            // IoU >= 0.95, scale within 5%, fingers within 8%
};

struct FitBenchOptions {
  int photos = 10;
  unsigned first_seed = 100;
  void Check() const;
};

std::vector<FitBenchRecord> RunFitBench(const FitBenchOptions& options);

}  // namespace sleight
