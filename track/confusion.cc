#include "track/confusion.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>

#include "util/error.h"
#include "util/random.h"

namespace sleight {

ConfusionMatrix::ConfusionMatrix(std::vector<std::string> labels)
    : labels_(std::move(labels)),
      counts_(labels_.size() * labels_.size()),
      unanswered_(labels_.size()) {}

void ConfusionMatrix::Add(int truth, int predicted) {
  SLEIGHT_ASSERT(truth >= 0 && truth < n() && predicted >= -1 && predicted < n(),
                 "labels in range");
  ++total_;
  if (predicted < 0) {
    ++unanswered_[truth];
    return;
  }
  ++counts_[truth * n() + predicted];
  correct_ += truth == predicted;
}

double ConfusionMatrix::Recall(int label) const {
  long row = unanswered_[label];
  for (int p = 0; p < n(); ++p) row += Count(label, p);
  return row ? double(Count(label, label)) / row : 0;
}

Json ConfusionMatrix::ToJson() const {
  Json rows = Json::array();
  for (int t = 0; t < n(); ++t) {
    Json row = Json::array();
    for (int p = 0; p < n(); ++p) row.push_back(Count(t, p));
    rows.push_back(row);
  }
  return Json{{"labels", labels_}, {"counts", rows}, {"unanswered", unanswered_}};
}

Image8 ConfusionMatrix::Draw(const std::string& title) const {
  const int cell = 26, margin = 40, top = 56;
  const int side = margin + cell * n() + 10;
  cv::Mat canvas(top + cell * n() + 30, side + cell, CV_8UC3, cv::Scalar(250, 250, 250));
  cv::putText(canvas, title, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {20, 20, 20}, 1,
              cv::LINE_AA);
  auto text = [&](const std::string& s, int x, int y, double scale, cv::Scalar colour) {
    int base = 0;
    const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
    cv::putText(canvas, s, {x - size.width / 2, y + size.height / 2},
                cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
  };
  for (int i = 0; i < n(); ++i) {
    text(labels_[i], margin + cell * i + cell / 2, top - 10, 0.45,
         {60, 60, 60});  // predicted
    text(labels_[i], margin / 2, top + cell * i + cell / 2, 0.45, {60, 60, 60});  // true
  }
  for (int t = 0; t < n(); ++t) {
    long row = unanswered_[t];
    for (int p = 0; p < n(); ++p) row += Count(t, p);
    for (int p = 0; p < n(); ++p) {
      const long c = Count(t, p);
      if (c == 0) continue;
      const double f = row ? double(c) / row : 0;
      // The canvas holds RGB: green on the diagonal, red off it.
      const cv::Scalar colour =
          t == p ? cv::Scalar(255 - 180 * f, 255 - 60 * f, 255 - 180 * f)
                 : cv::Scalar(255 - 30 * f, 255 - 200 * f, 255 - 200 * f);
      const cv::Rect r(margin + cell * p, top + cell * t, cell, cell);
      cv::rectangle(canvas, r, colour, cv::FILLED);
      text(std::to_string(c), r.x + cell / 2, r.y + cell / 2, 0.33, {20, 20, 20});
    }
  }
  for (int i = 0; i <= n(); ++i) {
    cv::line(canvas, {margin, top + cell * i}, {margin + cell * n(), top + cell * i},
             {210, 210, 210});
    cv::line(canvas, {margin + cell * i, top}, {margin + cell * i, top + cell * n()},
             {210, 210, 210});
  }
  text("rows: truth, columns: prediction", side / 2, top + cell * n() + 16, 0.4,
       {90, 90, 90});
  Image8 out(canvas.cols, canvas.rows, 3);
  for (int y = 0; y < canvas.rows; ++y)
    std::memcpy(out.row(y), canvas.ptr(y), size_t(canvas.cols) * 3);
  return out;
}

Json AccuracyInterval::ToJson() const {
  return {{"accuracy", accuracy},
          {"low", low},
          {"high", high},
          {"level", level},
          {"resamples", resamples}};
}

void BootstrapOptions::Check() const {
  if (resamples < 100 || resamples > 1000000)
    throw OptionError("resamples", "expected 100..1000000");
  if (!(level > 0 && level < 1))
    throw OptionError("level", "expected a fraction in (0, 1)");
}

AccuracyInterval BootstrapAccuracy(const std::vector<uint8_t>& correct,
                                   const BootstrapOptions& options) {
  return BootstrapAccuracy(std::vector<double>(correct.begin(), correct.end()), options);
}

AccuracyInterval BootstrapAccuracy(const std::vector<double>& score,
                                   const BootstrapOptions& options) {
  options.Check();
  AccuracyInterval out;
  out.resamples = options.resamples;
  out.level = options.level;
  const size_t n = score.size();
  if (n == 0) return out;
  double hits = 0;
  for (double s : score) hits += std::clamp(s, 0.0, 1.0);
  out.accuracy = hits / double(n);
  std::mt19937_64 rng(SplitMix64(options.seed));
  std::uniform_int_distribution<size_t> pick(0, n - 1);
  std::vector<double> means(size_t(options.resamples));
  for (double& mean : means) {
    double h = 0;
    for (size_t i = 0; i < n; ++i) h += std::clamp(score[pick(rng)], 0.0, 1.0);
    mean = h / double(n);
  }
  std::sort(means.begin(), means.end());
  // The nearest-rank quantiles of the sorted resampled accuracies.
  auto quantile = [&](double q) {
    const long k = std::lround(q * double(means.size() - 1));
    return means[size_t(std::clamp<long>(k, 0, long(means.size()) - 1))];
  };
  out.low = quantile((1 - options.level) / 2);
  out.high = quantile((1 + options.level) / 2);
  return out;
}

}  // namespace sleight
