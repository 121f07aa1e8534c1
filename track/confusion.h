// Confusion matrices: counts of (true, predicted) labels, their figures, and
// the picture the evaluation reports show.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "util/image.h"
#include "util/json_file.h"

namespace sleight {

class ConfusionMatrix {
 public:
  explicit ConfusionMatrix(std::vector<std::string> labels);
  // `predicted` -1: no answer (no hand found); counted as wrong.
  void Add(int truth, int predicted);
  long total() const { return total_; }
  long correct() const { return correct_; }
  double accuracy() const { return total_ ? double(correct_) / total_ : 0; }
  double Recall(int label) const;  // of one true label
  long Count(int truth, int predicted) const { return counts_[truth * n() + predicted]; }
  long Unanswered(int truth) const { return unanswered_[truth]; }
  int n() const { return int(labels_.size()); }
  const std::vector<std::string>& labels() const { return labels_; }
  // {"labels": [...], "counts": [[...], ...], "unanswered": [...]}
  Json ToJson() const;
  // Rows are true labels, columns predictions; cells shaded by the row's
  // fraction, the diagonal in green and errors in red, with counts.
  Image8 Draw(const std::string& title) const;

 private:
  std::vector<std::string> labels_;
  std::vector<long> counts_, unanswered_;
  long total_ = 0, correct_ = 0;
};

// A percentile bootstrap interval of an accuracy (Efron and Tibshirani, "An
// Introduction to the Bootstrap", 1993, section 13.3): the test items are
// resampled with replacement `resamples` times and the accuracy's
// (1 - level) / 2 and (1 + level) / 2 quantiles taken. It says how far the
// figure could move on another draw of photos like these, not on other
// people.
struct AccuracyInterval {
  double accuracy = 0;       // of the items themselves
  double low = 0, high = 0;  // the interval; all three 0 without items
  int resamples = 0;
  double level = 0;
  Json ToJson() const;  // {"accuracy", "low", "high", "level", "resamples"}
};

struct BootstrapOptions {
  int resamples = 2000;  // resamplings of the test items
  double level = 0.95;   // the interval's coverage
  uint64_t seed = 1;     // the resampling's seed
  void Check() const;    // OptionError naming the field
};

// `correct`: one entry a test item, nonzero where it was recognised.
AccuracyInterval BootstrapAccuracy(const std::vector<uint8_t>& correct,
                                   const BootstrapOptions& options = {});
// The same for items scored in [0, 1] each: the fraction of repeated trials
// (several rendered databases, say) that got the item right. The items, not
// the trials, are resampled: a photo tested three times is still one photo.
AccuracyInterval BootstrapAccuracy(const std::vector<double>& score,
                                   const BootstrapOptions& options = {});

}  // namespace sleight
