// What `sleight letters check` runs: every entry of a pose library checked
// for what the tracker needs of it (section 6 of the paper: familiar
// configurations the interpolation passes between): within the joint
// limits, no deep collision, fingers in natural order or a disengagement
// named, its distance to a tracked reference, and the other entry whose
// front silhouette is most like it.
#pragma once

#include <string>
#include <vector>

#include "models/hand_rig.h"
#include "models/pose_library.h"
#include "models/tracked_poses.h"
#include "util/json_file.h"

namespace sleight {

struct LettersCheckOptions {
  const HandRig* rig = nullptr;          // required
  const PoseLibrary* library = nullptr;  // required
  std::vector<std::string> poses;        // the entries checked (empty: the 24 letters)
  std::vector<TrackedPose> tracked;      // a tracked reference (empty: none)
  int silhouette_size = 128;             // the front silhouettes compared, pixels
  // OptionError naming the field: "poses" (an entry the library lacks), ...
  void Check() const;
};

struct LetterCheck {
  std::string name;
  bool within_limits = true;
  double deepest_mm = 0;       // the deepest contact between two parts
  std::string deepest_finger;  // its finger ("" without a contact)
  bool deep_collision = false;
  std::string natural_order;  // the violations and the disengagement, as the table says
  std::string disengagement;
  bool tracked = false;  // a tracked reference of the same letter exists
  double tracked_mean_mm = 0, tracked_max_mm = 0;
  std::string most_alike;  // the other entry with the closest front silhouette
  double most_alike_iou = 0;
  bool problem =
      false;  // outside the limits, deep, or out of order without a disengagement
};

struct LettersCheckSummary {
  std::vector<LetterCheck> letters;
  int problems = 0;
  // The table `letters check` prints: a header, a line per entry, "N problems".
  std::string Table() const;
  Json ToJson() const;  // the report: {"letters": [...], "problems": N}
};

LettersCheckSummary CheckLetters(const LettersCheckOptions& options);

}  // namespace sleight
