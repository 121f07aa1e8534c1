#include "fit/face_detector.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "render/cv_image.h"
#include "util/error.h"

namespace sleight {

struct FaceDetector::Cascade {
  cv::CascadeClassifier classifier;
};

void FaceOptions::Check() const {
  if (detect_side < 64 || detect_side > 4096)
    throw OptionError("detect_side", "must be 64..4096 pixels");
  if (min_face_px < 24 || min_face_px > detect_side)
    throw OptionError("min_face_px",
                      "must be from 24 (the cascade's window) to detect_side",
                      {"detect_side"});
  if (min_neighbors < 1 || min_neighbors > 50)
    throw OptionError("min_neighbors", "must be 1..50");
}

std::string DefaultFaceCascadePath() {
  const char* env = std::getenv("SLEIGHT_FACE_CASCADE");
  return env != nullptr && *env != '\0' ? env : SLEIGHT_FACE_CASCADE;
}

FaceDetector::FaceDetector(const FaceOptions& options, const std::string& cascade)
    : options_(options), path_(cascade) {
  options.Check();
  if (!std::ifstream(cascade).good())
    throw FileError(
        cascade,
        "cannot read the face detector's cascade (Debian's opencv-data installs it; "
        "SLEIGHT_FACE_CASCADE names another)");
  Return(Borrow());  // load one now, so that a bad file fails here
}

FaceDetector::~FaceDetector() = default;

std::unique_ptr<FaceDetector::Cascade> FaceDetector::Borrow() const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!idle_.empty()) {
      std::unique_ptr<Cascade> c = std::move(idle_.back());
      idle_.pop_back();
      return c;
    }
  }
  // CascadeClassifier keeps scratch buffers, so threads cannot share one.
  auto c = std::make_unique<Cascade>();
  bool loaded = false;
  try {
    loaded = c->classifier.load(path_) && !c->classifier.empty();
  } catch (const cv::Exception&) {
  }
  if (!loaded) throw FileError(path_, "not an OpenCV cascade the face detector can load");
  return c;
}

void FaceDetector::Return(std::unique_ptr<Cascade> cascade) const {
  std::lock_guard<std::mutex> lock(mutex_);
  idle_.push_back(std::move(cascade));
}

std::vector<FaceBox> FaceDetector::Detect(const Image8& image) const {
  SLEIGHT_ASSERT(image.channels == 1 || image.channels == 3,
                 "Detect needs a grey or RGB image");
  std::vector<FaceBox> faces;
  if (image.width < 24 || image.height < 24) return faces;
  // Reduced first, then grey: the colour conversion of a large frame costs
  // more than the reduction.
  cv::Mat reduced, small;
  const double scale = ReduceToSide(View(image), options_.detect_side, &reduced);
  if (image.channels == 3)
    cv::cvtColor(reduced, small, cv::COLOR_RGB2GRAY);
  else
    small = reduced.clone();  // equalizeHist writes in place
  if (small.cols < options_.min_face_px || small.rows < options_.min_face_px)
    return faces;
  cv::equalizeHist(small, small);
  std::vector<cv::Rect> boxes;
  std::unique_ptr<Cascade> cascade = Borrow();
  cascade->classifier.detectMultiScale(
      small, boxes, 1.1, options_.min_neighbors, 0,
      cv::Size(options_.min_face_px, options_.min_face_px));
  Return(std::move(cascade));
  for (const cv::Rect& b : boxes)
    faces.push_back({b.x / scale, b.y / scale, b.width / scale, b.height / scale});
  return faces;
}

const FaceDetector& FaceDetector::Shared() {
  static const FaceDetector detector;
  return detector;
}

bool HasFaceSkin(const FaceBox& f, double scale, const cv::Mat& skin) {
  SLEIGHT_ASSERT(skin.type() == CV_8UC1, "HasFaceSkin needs a one-channel mask");
  const cv::Rect box(int(std::lround(f.x * scale)), int(std::lround(f.y * scale)),
                     int(std::lround(f.width * scale)),
                     int(std::lround(f.height * scale)));
  if (box.width < 8 || box.height < 8 ||
      (box & cv::Rect(0, 0, skin.cols, skin.rows)) != box)
    return false;
  // The non-skin that the box's own skin encloses: flood the not-skin from
  // the box's border; what stays is holes. Eyes and brows are holes in a
  // face; the gaps between fingers open onto the background around them.
  cv::Mat holes = skin(box) == 0;
  cv::Mat flood;
  cv::copyMakeBorder(holes, flood, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(255));
  cv::floodFill(flood, cv::Point(0, 0), cv::Scalar(0));
  holes = flood(cv::Rect(1, 1, box.width, box.height)).clone();
  const cv::Mat face_skin = skin(box);
  const auto fraction = [&](const cv::Mat& m, double x0, double y0, double x1,
                            double y1) {
    const cv::Rect w(int(x0 * box.width), int(y0 * box.height),
                     std::max(1, int((x1 - x0) * box.width)),
                     std::max(1, int((y1 - y0) * box.height)));
    return double(cv::countNonZero(m(w))) / w.area();
  };
  // OpenCV's frontal cascade frames brows to mouth: the eyes sit about 0.4
  // down, 0.3 in from either side.
  const double bridge = fraction(face_skin, 0.44, 0.3, 0.56, 0.55);
  const double cheeks = fraction(face_skin, 0.15, 0.55, 0.85, 0.7);
  const double left_eye = fraction(holes, 0.15, 0.22, 0.45, 0.5);
  const double right_eye = fraction(holes, 0.55, 0.22, 0.85, 0.5);
  return bridge >= 0.7 && cheeks >= 0.7 && left_eye >= 0.04 && right_eye >= 0.04 &&
         left_eye <= 0.7 && right_eye <= 0.7;
}

int EraseFaces(const std::vector<FaceBox>& faces, double scale, cv::Mat* skin,
               cv::Mat* erased_region) {
  SLEIGHT_ASSERT(skin->type() == CV_8UC1, "EraseFaces needs a one-channel mask");
  int erased = 0;
  if (erased_region) *erased_region = cv::Mat();
  for (const FaceBox& f : faces) {
    if (!HasFaceSkin(f, scale, *skin)) continue;
    // The face from the hairline to the chin: the box spans cheek to cheek
    // and about the middle of the forehead to below the mouth.
    const cv::Point centre(int(std::lround(f.cx() * scale)),
                           int(std::lround((f.cy() + 0.05 * f.height) * scale)));
    const cv::Size axes(int(std::ceil(0.55 * f.width * scale)),
                        int(std::ceil(0.72 * f.height * scale)));
    cv::ellipse(*skin, centre, axes, 0, 0, 360, cv::Scalar(0), -1);
    if (erased_region) {
      if (erased_region->empty()) *erased_region = cv::Mat::zeros(skin->size(), CV_8UC1);
      cv::ellipse(*erased_region, centre, axes, 0, 0, 360, cv::Scalar(255), -1);
    }
    ++erased;
  }
  return erased;
}

}  // namespace sleight
