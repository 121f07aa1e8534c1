#include "models/hand_shape.h"

#include <cmath>

#include "util/error.h"
#include "util/strings.h"

namespace sleight {
namespace {
constexpr int kShapeVersion = 1;
constexpr double kMinScale = 0.3, kMaxScale = 3.0;
constexpr double kMinFactor = 0.5, kMaxFactor = 2.0;

void CheckField(const char* name, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi)
    throw OptionError("shape: " + std::string(name) + " = " + FormatNumber(value) +
                      " is outside [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
}
}  // namespace

void HandShape::Check() const {
  CheckField("scale", scale, kMinScale, kMaxScale);
  CheckField("palm_width", palm_width, kMinFactor, kMaxFactor);
  CheckField("palm_length", palm_length, kMinFactor, kMaxFactor);
  CheckField("thickness", thickness, kMinFactor, kMaxFactor);
  for (int f = 0; f < kNumFingers; ++f)
    CheckField((std::string("finger_length.") + FingerName(Finger(f))).c_str(),
               finger_length[f], kMinFactor, kMaxFactor);
}

Json ShapeToJson(const HandShape& shape) {
  Json json;
  json["format"] = "sleight-shape";
  json["version"] = kShapeVersion;
  json["scale"] = shape.scale;
  json["palm_width"] = shape.palm_width;
  json["palm_length"] = shape.palm_length;
  json["thickness"] = shape.thickness;
  Json fingers = Json::object();
  for (int f = 0; f < kNumFingers; ++f)
    fingers[FingerName(Finger(f))] = shape.finger_length[f];
  json["finger_length"] = fingers;
  return json;
}

HandShape ShapeFromJson(const JsonView& json) {
  json.CheckFormat("sleight-shape", kShapeVersion);
  json.RejectUnknownKeys({"format", "version", "scale", "palm_width", "palm_length",
                          "thickness", "finger_length", "notes"});
  HandShape shape;
  if (auto v = json.Find("scale")) shape.scale = v->NumberIn(kMinScale, kMaxScale);
  if (auto v = json.Find("palm_width"))
    shape.palm_width = v->NumberIn(kMinFactor, kMaxFactor);
  if (auto v = json.Find("palm_length"))
    shape.palm_length = v->NumberIn(kMinFactor, kMaxFactor);
  if (auto v = json.Find("thickness"))
    shape.thickness = v->NumberIn(kMinFactor, kMaxFactor);
  if (auto fingers = json.Find("finger_length")) {
    for (const auto& [name, value] : fingers->Items()) {
      int finger = -1;
      for (int f = 0; f < kNumFingers; ++f)
        if (name == FingerName(Finger(f))) finger = f;
      if (finger < 0) value.Fail("unknown finger (thumb, index, middle, ring, pinky)");
      shape.finger_length[finger] = value.NumberIn(kMinFactor, kMaxFactor);
    }
  }
  return shape;
}

HandShape ReadShape(const std::string& path) {
  const Json json = ReadJsonFile(path);
  return ShapeFromJson(JsonView(json, path));
}

void WriteShape(const std::string& path, const HandShape& shape) {
  WriteJsonFile(path, ShapeToJson(shape));
}

}  // namespace sleight
