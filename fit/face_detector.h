// Faces, kept out of the hand (issue 14): a face is skin of the user's
// colour, often larger than the hand and beside it or touching it, so the
// skin detector alone takes it for the hand. OpenCV's frontal face cascade
// (Viola-Jones, from Debian's opencv-data) finds faces; their skin is
// erased from a skin mask before its components become hand regions.
#pragma once

#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "util/image.h"

namespace sleight {

// A face in an image's pixels (the cascade's box: brows to mouth).
struct FaceBox {
  double x = 0, y = 0, width = 0, height = 0;
  double cx() const { return x + width / 2; }
  double cy() const { return y + height / 2; }
};

struct FaceOptions {
  // Faces are looked for in the frame reduced so that its longer side is
  // at most this (192x144 for 640x480, 108x192 for a 480x852 phone frame):
  // the cascade's cost grows with the pixels, and a face next to a hand
  // held up to the camera is large.
  int detect_side = 192;
  // The smallest face, in pixels of the reduced frame (the cascade's own
  // window is 24): faces narrower than 24 / detect_side of the frame's
  // longer side are not found.
  int min_face_px = 24;
  // Overlapping detections a face needs (OpenCV's minNeighbors): 4 keeps
  // the few chance boxes on hands and wood grain out.
  int min_neighbors = 4;
  void Check() const;  // OptionError naming the field
};

// $SLEIGHT_FACE_CASCADE if set, else the cascade found at build time.
std::string DefaultFaceCascadePath();

class FaceDetector {
 public:
  // FileError naming the file if the cascade cannot be read.
  explicit FaceDetector(const FaceOptions& options = {},
                        const std::string& cascade = DefaultFaceCascadePath());
  ~FaceDetector();
  // Faces in an RGB or grey image, in its pixels. Safe to call from several
  // threads at once (each borrows its own copy of the cascade).
  std::vector<FaceBox> Detect(const Image8& image) const;
  const FaceOptions& options() const { return options_; }

  // One detector for the whole program, loaded on first use.
  static const FaceDetector& Shared();

 private:
  struct Cascade;
  std::unique_ptr<Cascade> Borrow() const;
  void Return(std::unique_ptr<Cascade> cascade) const;

  FaceOptions options_;
  std::string path_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<Cascade>> idle_;
};

// Whether the skin mask (255 skin, 0 not) inside a detected box has a
// face's pattern: skin across the nose bridge and the cheeks, and in each
// eye's window the holes that eyes and brows make. The cascade alone finds
// "faces" on palms and fists (5% of the Massey hand photos); a palm's skin
// has no eye holes. `scale` is mask pixels per box pixel.
bool HasFaceSkin(const FaceBox& face, double scale, const cv::Mat& skin);

// Erases each face that HasFaceSkin from `skin`: an ellipse about the box
// grown to the hairline and the chin. Returns the number erased;
// `erased` (optional) gets a mask of the ellipses.
int EraseFaces(const std::vector<FaceBox>& faces, double scale, cv::Mat* skin,
               cv::Mat* erased = nullptr);

}  // namespace sleight
