// A hand's shape: how a user's hand differs from the rig's.
#pragma once

#include <array>
#include <string>

#include "models/joints.h"
#include "util/json_file.h"

namespace sleight {

// Multipliers on the rig's geometry (1 = the rig as drawn). They act on the
// bones and on the skinned mesh alike (see kinematics.h): `scale` on the
// whole hand about the wrist, `palm_width` across the palm, `palm_length`
// from the wrist to the knuckles, `finger_length` along each finger's
// phalanges (the thumb's metacarpal included), and `thickness` across every
// bone (the hand's depth and the fingers' girth).
struct HandShape {
  double scale = 1.0;
  double palm_width = 1.0;
  double palm_length = 1.0;
  double thickness = 1.0;
  std::array<double, kNumFingers> finger_length{1.0, 1.0, 1.0, 1.0, 1.0};  // by Finger

  // Throws OptionError naming the field outside its range: scale in
  // [0.3, 3], the others in [0.5, 2].
  void Check() const;
  bool operator==(const HandShape&) const = default;
};

// JSON: {"format": "sleight-shape", "version": 1, "scale": 1, "palm_width": 1,
//        "palm_length": 1, "thickness": 1,
//        "finger_length": {"thumb": 1, "index": 1, "middle": 1, "ring": 1, "pinky": 1}}
// Fields left out are 1.
Json ShapeToJson(const HandShape& shape);
HandShape ShapeFromJson(const JsonView& json);
HandShape ReadShape(const std::string& path);
void WriteShape(const std::string& path, const HandShape& shape);

}  // namespace sleight
