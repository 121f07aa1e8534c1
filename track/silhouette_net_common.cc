// What silhouette_net.h declares that needs no libtorch: the canonical
// silhouette, the options, the combined score.
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "track/features.h"
#include "track/silhouette_net.h"
#include "util/error.h"

namespace sleight {

std::vector<uint8_t> CanonicalSilhouette(const Image8& mask) {
  const Circle c = CircumCircle(mask);
  if (!(c.radius > 0)) return {};
  // As the ring feature's canonical hand (features.cc) at radius 32, whose
  // 65-pixel square the networks see the first 64 rows and columns of.
  constexpr double kRadius = kSilhouetteSide / 2;
  const double s = kRadius / c.radius;
  const cv::Mat warp = (cv::Mat_<double>(2, 3) << s, 0, kRadius + 0.5 - s * c.cx, 0, s,
                        kRadius + 0.5 - s * c.cy);
  const cv::Mat view(mask.height, mask.width, CV_8UC1,
                     const_cast<uint8_t*>(mask.pixels.data()));
  cv::Mat out;
  cv::warpAffine(view, out, warp, {kSilhouetteSide, kSilhouetteSide}, cv::INTER_AREA,
                 cv::BORDER_CONSTANT, 0);
  return std::vector<uint8_t>(out.datastart, out.dataend);
}

int DefaultNetworkCount() { return HaveSilhouetteNets() ? 5 : 0; }

void SilhouetteNetOptions::Check() const {
  if (networks < 0 || networks > 16) throw OptionError("networks", "must be 0..16");
  if (epochs < 1 || epochs > 100) throw OptionError("epochs", "must be 1..100");
  if (width < 2 || width > 128) throw OptionError("width", "must be 2..128");
  if (!(learning_rate > 0 && learning_rate <= 1))
    throw OptionError("learning_rate", "must be in (0, 1]");
  if (batch < 2 || batch > 4096) throw OptionError("batch", "must be 2..4096");
  if (!(temperature > 0 && temperature <= 1000))
    throw OptionError("temperature", "must be in (0, 1000]");
  if (threads < 0 || threads > 1024) throw OptionError("threads", "must be 0..1024");
  if (networks > 0 && !HaveSilhouetteNets())
    throw OptionError("networks",
                      "this Sleight was built without libtorch (install Debian's "
                      "libtorch-dev and build again)");
  if (networks > 0) LoadSilhouetteNets();
}

std::string SilhouetteNetSummary::ToString() const {
  std::ostringstream s;
  s << networks << " silhouette network" << (networks == 1 ? "" : "s") << " on "
    << samples << " samples in " << std::lround(seconds)
    << " s; last epoch's accuracy (augmented)";
  for (double a : train_accuracy) s << " " << std::lround(a * 1000) / 1000.0;
  return s.str();
}

void SilhouetteNets::set_temperature(double temperature) {
  SilhouetteNetOptions o = options_;
  o.temperature = temperature;
  o.networks = 0;  // only the temperature is checked here
  o.Check();
  options_.temperature = temperature;
}

std::vector<double> CombinedLetterScores(const std::vector<float>& log_p,
                                         const std::vector<double>& nearest_d2,
                                         double temperature) {
  SLEIGHT_ASSERT(log_p.size() == nearest_d2.size(), "a distance per letter");
  const double best = *std::min_element(nearest_d2.begin(), nearest_d2.end());
  // A query on a training sample (best 0) is that sample's letter.
  const double scale = temperature * std::max(best, 1e-12);
  std::vector<double> score(log_p.size());
  for (size_t c = 0; c < score.size(); ++c)
    score[c] = std::isfinite(nearest_d2[c]) ? double(log_p[c]) - nearest_d2[c] / scale
                                            : -std::numeric_limits<double>::infinity();
  return score;
}

}  // namespace sleight
