// A user profile: everything the later stages need of one user's hand,
// fitted from one photo. A folder holding profile.json and texture.png.
#pragma once

#include <string>
#include <vector>

#include "fit/hand_fitter.h"
#include "fit/skin_segmentation.h"
#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "models/pose_library.h"
#include "util/image.h"
#include "util/json_file.h"

namespace sleight {

struct UserProfile {
  Side hand = Side::kRight;
  HandShape shape;
  HandPose fitted_pose;  // the pose of the hand in the photo
  SkinColorModel skin;   // refined on the photo; the tracker's skin model
  PhotoCamera camera;    // the photo's camera assumptions
  std::string photo;     // the photo's path as given
  int photo_width = 0, photo_height = 0;
  Image8 texture;  // RGB through the rig's UVs
  double texture_coverage = 0;
  // The fit's figures, as in the report.
  double iou = 0;
  int evaluations = 0;
  double seconds = 0;  // this run's; not written (the same photo gives the same bytes)
  std::string termination;
  std::vector<std::string> warnings;
  // The user's own letter forms (sleight enroll: LETTER~FORM entries fitted
  // to their labelled photos), which synth renders beside the library's
  // letters; none for a profile fitted from one photo. DIR/forms.json.
  PoseLibrary forms;

  // Writes DIR/texture.png (and DIR/forms.json if there are forms), then
  // DIR/profile.json (each atomically; the JSON
  // last, so a folder without it is no profile). Creates DIR.
  void Write(const std::string& dir) const;
  // The folder `where`, or its profile.json named for it. FileError names
  // the file and key for anything missing or malformed.
  static UserProfile Read(const std::string& where);
  // profile.json alone, without the texture and forms: sets *texture_file
  // (and *forms_file, "" if none) to their names inside the profile folder.
  static UserProfile FromJson(const JsonView& root, std::string* texture_file,
                              std::string* forms_file = nullptr);
};

// A profile without a photo: the rig's shape and a made-up skin texture (for
// the demo, the benchmarks and tests).
UserProfile SyntheticProfile(Side hand, unsigned seed);

}  // namespace sleight
