#include "models/hand_pose.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "util/error.h"

namespace sleight {
namespace {
constexpr int kPoseVersion = 1;
constexpr double kMaxTranslationM = 100.0;
constexpr double kMaxAngleDeg = 360.0;
}  // namespace

std::array<double, HandPose::kNumParams> HandPose::ToVector() const {
  std::array<double, kNumParams> v{};
  v[0] = translation_m.x;
  v[1] = translation_m.y;
  v[2] = translation_m.z;
  v[3] = yaw_deg;
  v[4] = pitch_deg;
  v[5] = roll_deg;
  std::copy(angles_deg.begin(), angles_deg.end(), v.begin() + 6);
  return v;
}

HandPose HandPose::FromVector(const std::array<double, kNumParams>& v) {
  HandPose pose;
  pose.translation_m = {v[0], v[1], v[2]};
  pose.yaw_deg = v[3];
  pose.pitch_deg = v[4];
  pose.roll_deg = v[5];
  std::copy(v.begin() + 6, v.end(), pose.angles_deg.begin());
  return pose;
}

const char* HandPose::ParamName(int index) {
  static constexpr const char* kWrist[] = {"tx", "ty", "tz", "yaw", "pitch", "roll"};
  SLEIGHT_ASSERT(index >= 0 && index < kNumParams, "bad pose parameter index");
  return index < 6 ? kWrist[index] : DofName(index - 6);
}

void HandPose::Clamp() {
  for (int d = 0; d < kNumFingerDofs; ++d) {
    const DofLimit& limit = DofLimits(d);
    angles_deg[d] = std::clamp(angles_deg[d], limit.min_deg, limit.max_deg);
  }
}

void HandPose::Check() const {
  for (double v : ToVector())
    if (!std::isfinite(v)) throw OptionError("pose: a parameter is not a finite number");
  for (int i = 0; i < 3; ++i)
    if (std::abs(translation_m[i]) > kMaxTranslationM)
      throw OptionError("pose: wrist translation beyond " +
                        std::to_string(int(kMaxTranslationM)) + " m");
  for (double a : {yaw_deg, pitch_deg, roll_deg})
    if (std::abs(a) > kMaxAngleDeg)
      throw OptionError("pose: wrist angle beyond 360 degrees");
  for (int d = 0; d < kNumFingerDofs; ++d) {
    const DofLimit& limit = DofLimits(d);
    if (angles_deg[d] < limit.min_deg || angles_deg[d] > limit.max_deg) {
      std::ostringstream msg;
      msg << "pose: " << DofName(d) << " = " << angles_deg[d]
          << " deg is outside its limits [" << limit.min_deg << ", " << limit.max_deg
          << "]";
      throw OptionError(msg.str());
    }
  }
}

Json AnglesToJson(const HandPose& pose) {
  Json angles = Json::object();
  for (int d = 0; d < kNumFingerDofs; ++d) angles[DofName(d)] = pose.angles_deg[d];
  return angles;
}

void AnglesFromJson(const JsonView& angles, HandPose* pose) {
  for (const auto& [name, value] : angles.Items()) {
    const int dof = DofByName(name);
    if (dof < 0) value.Fail("unknown joint angle (see DofName in models/joints.h)");
    const DofLimit& limit = DofLimits(dof);
    pose->angles_deg[dof] = value.NumberIn(limit.min_deg, limit.max_deg);
  }
}

Json PoseToJson(const HandPose& pose) {
  Json wrist;
  wrist["translation_m"] = {pose.translation_m.x, pose.translation_m.y,
                            pose.translation_m.z};
  wrist["yaw_deg"] = pose.yaw_deg;
  wrist["pitch_deg"] = pose.pitch_deg;
  wrist["roll_deg"] = pose.roll_deg;
  Json json;
  json["format"] = "sleight-pose";
  json["version"] = kPoseVersion;
  json["wrist"] = wrist;
  json["angles_deg"] = AnglesToJson(pose);
  return json;
}

HandPose PoseFromJson(const JsonView& json) {
  json.CheckFormat("sleight-pose", kPoseVersion);
  json.RejectUnknownKeys({"format", "version", "wrist", "angles_deg", "notes"});
  HandPose pose;
  if (auto wrist = json.Find("wrist")) {
    wrist->RejectUnknownKeys({"translation_m", "yaw_deg", "pitch_deg", "roll_deg"});
    if (auto t = wrist->Find("translation_m")) {
      const std::vector<double> xyz = t->Numbers(3);
      for (double v : xyz)
        if (std::abs(v) > kMaxTranslationM)
          t->Fail("translation beyond " + std::to_string(int(kMaxTranslationM)) + " m");
      pose.translation_m = {xyz[0], xyz[1], xyz[2]};
    }
    if (auto v = wrist->Find("yaw_deg"))
      pose.yaw_deg = v->NumberIn(-kMaxAngleDeg, kMaxAngleDeg);
    if (auto v = wrist->Find("pitch_deg"))
      pose.pitch_deg = v->NumberIn(-kMaxAngleDeg, kMaxAngleDeg);
    if (auto v = wrist->Find("roll_deg"))
      pose.roll_deg = v->NumberIn(-kMaxAngleDeg, kMaxAngleDeg);
  }
  if (auto angles = json.Find("angles_deg")) AnglesFromJson(*angles, &pose);
  return pose;
}

HandPose ReadPose(const std::string& path) {
  const Json json = ReadJsonFile(path);
  return PoseFromJson(JsonView(json, path));
}

void WritePose(const std::string& path, const HandPose& pose) {
  WriteJsonFile(path, PoseToJson(pose));
}

}  // namespace sleight
