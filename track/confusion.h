// Confusion matrices: counts of (true, predicted) labels, their figures, and
// the picture the evaluation reports show.
#pragma once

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

}  // namespace sleight
