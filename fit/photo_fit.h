// From a photo of the open hand to a user profile: segment, fit, project
// the texture (the steps of `sleight fit`).
#pragma once

#include <string>
#include <vector>

#include "fit/forearm.h"
#include "fit/hand_fitter.h"
#include "fit/texture_projection.h"
#include "fit/user_profile.h"
#include "models/pose_library.h"

namespace sleight {

struct FitProfileOptions {
  const HandRig* rig = nullptr;
  const PoseLibrary* library = nullptr;
  std::string start = "5";  // the configuration to start from
  // An arm entering across the photo's border is cut this many palm radii
  // beyond the palm (the model ends at the wrist); 0: never.
  double forearm_cut_radii = kForearmCutRadii;
  FitOptions fit;
  TextureOptions texture;
};

struct FitProfileResult {
  UserProfile profile;
  FitResult fit;
  Image8 photo;       // as fitted (scaled down if it was large)
  Image8 photo_mask;  // the segmentation
  std::vector<std::string> warnings;
};

// Photo to profile: segment, fit, project the texture. FileError for an
// unreadable photo or one without a hand.
FitProfileResult FitProfileFromPhoto(const std::string& photo_path,
                                     const FitProfileOptions& options,
                                     const FitProgress& progress = nullptr);

// A photo does not say which hand it shows: fits both rigs and keeps the
// fit with the higher IoU (options.rig is ignored). The other hand's IoU
// goes to `other_iou`; `progress` sees the evaluations of both, in turn.
FitProfileResult FitProfileEitherHand(const std::string& photo_path, const HandRig& right,
                                      const HandRig& left, FitProfileOptions options,
                                      const FitProgress& progress = nullptr,
                                      double* other_iou = nullptr);

}  // namespace sleight
