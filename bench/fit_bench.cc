#include "bench/fit_bench.h"

#include <cmath>

#include "fit/hand_fitter.h"
#include "fit/skin_segmentation.h"
#include "fit/synthetic_photo.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "util/error.h"

namespace sleight {

bool FitBenchRecord::ok() const {
  return iou >= 0.95 && std::abs(scale_error) <= 0.05 && max_finger_error <= 0.08;
}

void FitBenchOptions::Check() const {
  if (photos < 1 || photos > 1000) throw OptionError("--photos: must be 1..1000");
}

std::vector<FitBenchRecord> RunFitBench(const FitBenchOptions& options) {
  options.Check();
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const HandPose open = PoseLibrary::Builtin().Get("5").pose;
  std::vector<FitBenchRecord> records;
  for (int i = 0; i < options.photos; ++i) {
    const unsigned seed = options.first_seed + unsigned(i);
    const SyntheticPhoto photo =
        MakeSyntheticPhoto(rig, open, PhotoCamera{}, SyntheticPhotoOptions{}, seed);
    const Segmentation segmentation = SegmentSkin(photo.rgb);
    for (bool cpu : {true, false}) {
      if (!cpu && !options.compare_opengl) continue;
      FitOptions fit_options;
      fit_options.cpu_silhouettes = cpu;
      const FitResult fit = FitHand(rig, segmentation.mask, open, fit_options);
      FitBenchRecord r{seed,
                       cpu,
                       fit.summary.seconds,
                       MaskIoU(fit.fitted_mask, photo.mask),
                       fit.shape.scale / photo.shape.scale - 1,
                       0};
      for (int f = 0; f < kNumFingers; ++f)
        r.max_finger_error = std::max(
            r.max_finger_error,
            std::abs(fit.shape.finger_length[f] / photo.shape.finger_length[f] - 1));
      records.push_back(r);
    }
  }
  return records;
}

}  // namespace sleight
