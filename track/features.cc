#include "track/features.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <opencv2/imgproc.hpp>

#include "render/cv_image.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {
namespace {

// Bilinear sample of a float image (zero outside).
float Bilinear(const cv::Mat& image, float x, float y) {
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const float fx = x - x0, fy = y - y0;
  auto at = [&](int xx, int yy) {
    return xx < 0 || yy < 0 || xx >= image.cols || yy >= image.rows
               ? 0.0f
               : image.at<float>(yy, xx);
  };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

// The DFT magnitudes of `image` sampled on the concentric circles around
// the canonical square's centre, appended to `feature`.
void AppendRings(const cv::Mat& image, const FeatureOptions& options,
                 std::vector<float>* feature) {
  const int r = options.canonical_radius_px;
  std::vector<std::complex<float>> samples, spectrum;
  for (int k = 1; k <= options.circles; ++k) {
    const int n = options.points_on_innermost * k;
    const double rho = double(k) / options.circles * r;
    samples.resize(n);
    for (int i = 0; i < n; ++i) {
      const double theta = 2 * M_PI * i / n;
      // Pixel centres sit at integer + 0.5; the circle's centre at r + 0.5.
      samples[i] = Bilinear(image, float(r + rho * std::cos(theta)),
                            float(r + rho * std::sin(theta)));
    }
    cv::Mat in(1, n, CV_32FC2, samples.data()), out;
    cv::dft(in, out);
    const auto* c = out.ptr<std::complex<float>>();
    const float norm = 1.0f / std::sqrt(float(n));
    for (int i = 0; i < n; ++i) feature->push_back(std::abs(c[i]) * norm);
  }
}

// 1 where `values` (CV_32F) exceed their median inside `mask`, 0 elsewhere,
// smoothed by `sigma`; empty if the mask is (section 4's lighting normalisation).
cv::Mat AboveMedian(const cv::Mat& values, const cv::Mat& mask, double sigma) {
  std::vector<float> inside;
  for (int y = 0; y < values.rows; ++y)
    for (int x = 0; x < values.cols; ++x)
      if (mask.at<uint8_t>(y, x)) inside.push_back(values.at<float>(y, x));
  if (inside.empty()) return {};
  std::nth_element(inside.begin(), inside.begin() + inside.size() / 2, inside.end());
  cv::Mat binary = cv::Mat::zeros(values.size(), CV_32F);
  binary.setTo(1.0f, (values > inside[inside.size() / 2]) & mask);
  if (sigma > 0) cv::GaussianBlur(binary, binary, cv::Size(), sigma);
  return binary;
}

void NormaliseTail(std::vector<float>* feature, size_t from) {
  double sum = 0;
  for (size_t i = from; i < feature->size(); ++i)
    sum += double((*feature)[i]) * (*feature)[i];
  if (sum <= 0) return;
  const float s = float(1.0 / std::sqrt(sum));
  for (size_t i = from; i < feature->size(); ++i) (*feature)[i] *= s;
}

// `image` resampled to the options' grid, unit length times the grid weight.
void AppendGrid(const cv::Mat& image, const FeatureOptions& options,
                std::vector<float>* feature) {
  cv::Mat grid;
  cv::resize(image, grid, cv::Size(options.grid_size, options.grid_size), 0, 0,
             cv::INTER_AREA);
  const size_t from = feature->size();
  for (int y = 0; y < grid.rows; ++y)
    for (int x = 0; x < grid.cols; ++x) feature->push_back(grid.at<float>(y, x));
  NormaliseTail(feature, from);
  for (size_t i = from; i < feature->size(); ++i)
    (*feature)[i] *= float(options.grid_weight);
}

}  // namespace

Circle CircumCircle(const Image8& mask) {
  SLEIGHT_ASSERT(mask.channels == 1, "CircumCircle needs a one-channel mask");
  std::vector<std::vector<cv::Point>> contours;
  cv::Mat binary = View(mask) > 0;
  cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Point> points;
  for (const auto& c : contours) points.insert(points.end(), c.begin(), c.end());
  if (points.empty()) return {};
  std::vector<cv::Point> hull;
  cv::convexHull(points, hull);
  cv::Point2f centre;
  float radius = 0;
  cv::minEnclosingCircle(hull, centre, radius);
  // Contour points are pixel centres; the circle encloses whole pixels.
  return {centre.x + 0.5, centre.y + 0.5, radius + 0.5};
}

Ellipse MomentEllipse(const Image8& mask) {
  SLEIGHT_ASSERT(mask.channels == 1, "MomentEllipse needs a one-channel mask");
  const cv::Moments m = cv::moments(View(mask) > 0, true);
  Ellipse e;
  if (m.m00 <= 0) return e;
  e.cx = m.m10 / m.m00 + 0.5;
  e.cy = m.m01 / m.m00 + 0.5;
  const double a = m.mu20 / m.m00, b = m.mu11 / m.m00, c = m.mu02 / m.m00;
  const double root = std::sqrt(4 * b * b + (a - c) * (a - c));
  const double l1 = (a + c + root) / 2, l2 = std::max(0.0, (a + c - root) / 2);
  e.major = 4 * std::sqrt(l1);  // a uniform ellipse's axis is 4 standard deviations long
  e.minor = 4 * std::sqrt(l2);
  // The direction in (u, v) is atan2(2b, a - c) / 2; flip v for the screen angle.
  double angle = -0.5 * std::atan2(2 * b, a - c) * 180 / M_PI;
  if (angle < 0) angle += 180;
  if (angle >= 180) angle -= 180;
  e.angle_deg = angle;
  return e;
}

FeatureOptions FeatureOptions::Paper() {
  FeatureOptions options;
  options.channels = kChannelGrey;
  options.normalise_channels = false;
  return options;
}

void FeatureOptions::Check() const {
  if (circles < 1 || circles > 200) throw OptionError("circles", "must be 1..200");
  if (points_on_innermost < 1 || points_on_innermost > 100)
    throw OptionError("points_on_innermost", "must be 1..100");
  if (canonical_radius_px < 8 || canonical_radius_px > 512)
    throw OptionError("canonical_radius_px", "must be 8..512");
  if (!(smoothing_width_px >= 0 && smoothing_width_px <= 64))
    throw OptionError("smoothing_width_px", "must be 0..64");
  if ((channels & (kChannelGrey | kChannelSilhouette | kChannelDetail)) == 0 ||
      channels > 63)
    throw OptionError("channels", "need grey, silhouette or detail rings");
  if (grid_size < 2 || grid_size > 64) throw OptionError("grid_size", "must be 2..64");
  if (!(grid_weight >= 0 && grid_weight <= 100))
    throw OptionError("grid_weight", "must be 0..100");
  if (!(detail_scale > 0 && detail_scale <= 1))
    throw OptionError("detail_scale", "must be in (0, 1]");
  if (!(orientation_weight >= 0 && orientation_weight <= 100))
    throw OptionError("orientation_weight", "must be 0..100");
}

int FeatureOptions::ring_values() const {
  return points_on_innermost * circles * (circles + 1) / 2;
}

int FeatureOptions::dimension() const {
  const int rings = ((channels & kChannelGrey) ? 1 : 0) +
                    ((channels & kChannelSilhouette) ? 1 : 0) +
                    ((channels & kChannelDetail) ? 1 : 0);
  return rings * ring_values() + ((channels & kChannelOrientation) ? 4 : 0) +
         ((channels & kChannelGrid) ? grid_size * grid_size : 0) +
         ((channels & kChannelDetailGrid) ? grid_size * grid_size : 0);
}

std::string FeatureOptions::ChannelNames() const {
  std::vector<std::string> names;
  if (channels & kChannelGrey) names.push_back("grey");
  if (channels & kChannelSilhouette) names.push_back("silhouette");
  if (channels & kChannelDetail) names.push_back("detail");
  if (channels & kChannelGrid) names.push_back("grid");
  if (channels & kChannelDetailGrid) names.push_back("detail-grid");
  if (channels & kChannelOrientation) names.push_back("orientation");
  return JoinStrings(names, "+");
}

unsigned FeatureOptions::ParseChannels(const std::string& names) {
  unsigned channels = 0;
  for (const std::string& name : SplitString(names, '+')) {
    if (name == "grey")
      channels |= kChannelGrey;
    else if (name == "silhouette")
      channels |= kChannelSilhouette;
    else if (name == "orientation")
      channels |= kChannelOrientation;
    else if (name == "detail")
      channels |= kChannelDetail;
    else if (name == "grid")
      channels |= kChannelGrid;
    else if (name == "detail-grid")
      channels |= kChannelDetailGrid;
    else
      throw OptionError("channels", "unknown channel '" + name +
                                        "' (grey, silhouette, detail, orientation)");
  }
  return channels;
}

namespace {

// The hand referred to its circle (section 4: translation and scale): the
// masked grey image and the mask warped to a square of side 2R + 1 with
// the circle's centre at its middle and its radius R.
struct CanonicalHand {
  cv::Mat grey, mask;  // CV_8UC1; the mask 0 or 255
};
CanonicalHand Canonical(const Image8& grey, const Image8& mask, const Circle& circle,
                        int r) {
  const int side = 2 * r + 1;
  const double s = r / circle.radius;
  const cv::Mat warp = (cv::Mat_<double>(2, 3) << s, 0, r + 0.5 - s * circle.cx, 0, s,
                        r + 0.5 - s * circle.cy);
  // Only the circle's square matters: mask the grey image there alone.
  const cv::Rect square =
      cv::Rect(int(circle.cx - circle.radius) - 1, int(circle.cy - circle.radius) - 1,
               int(2 * circle.radius) + 3, int(2 * circle.radius) + 3) &
      cv::Rect(0, 0, grey.width, grey.height);
  const cv::Mat mask_roi = View(mask)(square) > 0;
  cv::Mat masked = cv::Mat::zeros(square.size(), CV_8UC1);
  View(grey)(square).copyTo(masked, mask_roi);
  cv::Mat roi_warp = warp.clone();
  roi_warp.at<double>(0, 2) += s * square.x;
  roi_warp.at<double>(1, 2) += s * square.y;
  const int interpolation = s < 1 ? cv::INTER_AREA : cv::INTER_LINEAR;
  CanonicalHand c;
  cv::warpAffine(masked, c.grey, roi_warp, cv::Size(side, side), interpolation,
                 cv::BORDER_CONSTANT, 0);
  cv::warpAffine(mask_roi, c.mask, roi_warp, cv::Size(side, side), cv::INTER_LINEAR,
                 cv::BORDER_CONSTANT, 0);
  c.mask = c.mask >= 128;
  return c;
}

// Directional light shades a whole side of the hand, which the median
// threshold turns into a half-moon; the grey level less its local mean
// (normalised convolution inside the silhouette, at `local` pixels) keeps
// the creases and the edges of folded fingers and drops the shading.
// Empty if the hand has no grey levels to threshold.
cv::Mat DetailBinary(const CanonicalHand& c, double local, double sigma) {
  cv::Mat grey_f, inside;
  c.grey.convertTo(grey_f, CV_32F);
  c.mask.convertTo(inside, CV_32F, 1.0 / 255);
  cv::Mat mean_num, mean_den;
  cv::GaussianBlur(grey_f.mul(inside), mean_num, cv::Size(), local);
  cv::GaussianBlur(inside, mean_den, cv::Size(), local);
  const cv::Mat detail = grey_f - mean_num / cv::max(mean_den, 1e-3);
  return AboveMedian(detail, c.mask, sigma);
}

// The axis (doubled angle: undirected), weighted by elongation, and the
// direction from the circle's centre to the silhouette's centroid
// (directed: fingers up or down), in units of the radius.
void AppendOrientation(const Image8& mask, const Circle& circle, double weight,
                       std::vector<float>* feature) {
  const Ellipse e = MomentEllipse(mask);
  const double elongation = e.major > 0 ? 1 - e.minor / e.major : 0;
  const double t = 2 * e.angle_deg * M_PI / 180, w = weight;
  feature->push_back(float(w * elongation * std::cos(t)));
  feature->push_back(float(w * elongation * std::sin(t)));
  feature->push_back(float(w * (e.cx - circle.cx) / circle.radius));
  feature->push_back(float(w * (e.cy - circle.cy) / circle.radius));
}

}  // namespace

std::vector<float> InvariantFeature(const Image8& grey, const Image8& mask,
                                    const FeatureOptions& options) {
  options.Check();
  SLEIGHT_ASSERT(grey.channels == 1 && mask.channels == 1 && grey.width == mask.width &&
                     grey.height == mask.height,
                 "InvariantFeature needs a grey image and a mask of one size");
  const Circle circle = CircumCircle(mask);
  if (circle.radius <= 0) return {};
  const int r = options.canonical_radius_px;
  const CanonicalHand canonical = Canonical(grey, mask, circle, r);
  const double sigma = options.smoothing_width_px / 2.3548;  // full width at half maximum
  std::vector<float> feature;
  feature.reserve(options.dimension());
  // One channel's rings, each channel scaled to unit length if asked.
  const auto rings = [&](const cv::Mat& image) {
    const size_t from = feature.size();
    AppendRings(image, options, &feature);
    if (options.normalise_channels) NormaliseTail(&feature, from);
  };
  if (options.channels & kChannelGrey) {
    // Threshold at the hand's median grey level (the paper's lighting
    // normalisation), then smooth.
    cv::Mat grey_f;
    canonical.grey.convertTo(grey_f, CV_32F);
    const cv::Mat binary = AboveMedian(grey_f, canonical.mask, sigma);
    if (binary.empty()) return {};
    rings(binary);
  }
  cv::Mat silhouette;
  canonical.mask.convertTo(silhouette, CV_32F, 1.0 / 255);
  if (options.channels & kChannelSilhouette) {
    cv::Mat smooth = silhouette.clone();
    if (sigma > 0) cv::GaussianBlur(smooth, smooth, cv::Size(), sigma);
    rings(smooth);
  }
  cv::Mat detail_binary;
  if (options.channels & (kChannelDetail | kChannelDetailGrid)) {
    detail_binary = DetailBinary(canonical, options.detail_scale * r, sigma);
    if (detail_binary.empty()) return {};
  }
  if (options.channels & kChannelDetail) rings(detail_binary);
  // The silhouette as it stands, on a coarse grid over the circle's square.
  if (options.channels & kChannelGrid) AppendGrid(silhouette, options, &feature);
  if (options.channels & kChannelDetailGrid) AppendGrid(detail_binary, options, &feature);
  if (options.channels & kChannelOrientation)
    AppendOrientation(mask, circle, options.orientation_weight, &feature);
  return feature;
}

namespace {

// Swaps the columns of the grid of `size` x `size` values at `from`.
void MirrorGrid(std::vector<float>* feature, size_t from, int size) {
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size / 2; ++x)
      std::swap((*feature)[from + y * size + x],
                (*feature)[from + y * size + size - 1 - x]);
}

}  // namespace

std::vector<float> MirroredFeature(const std::vector<float>& feature,
                                   const FeatureOptions& options) {
  if (feature.empty()) return {};
  SLEIGHT_ASSERT(int(feature.size()) == options.dimension(),
                 "MirroredFeature: the feature is not of these options");
  std::vector<float> mirrored = feature;
  const int rings = ((options.channels & kChannelGrey) ? 1 : 0) +
                    ((options.channels & kChannelSilhouette) ? 1 : 0) +
                    ((options.channels & kChannelDetail) ? 1 : 0);
  size_t at = size_t(rings) * options.ring_values();
  const size_t grid = size_t(options.grid_size) * options.grid_size;
  for (const unsigned channel : {unsigned(kChannelGrid), unsigned(kChannelDetailGrid)}) {
    if (!(options.channels & channel)) continue;
    MirrorGrid(&mirrored, at, options.grid_size);
    at += grid;
  }
  if (options.channels & kChannelOrientation) {
    mirrored[at + 1] = -mirrored[at + 1];  // the doubled axis angle's sine
    mirrored[at + 2] = -mirrored[at + 2];  // the centroid's horizontal offset
  }
  return mirrored;
}

}  // namespace sleight
