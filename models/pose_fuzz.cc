// Fuzz target: a pose file (PoseFromJson). What it accepts passes
// HandPose::Check and reads back unchanged from what PoseToJson writes.
#include "models/hand_pose.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto json = fuzz::JsonInput(data, size);
  if (!json) return 0;
  const auto pose =
      fuzz::Parsed([&] { return PoseFromJson(JsonView(*json, fuzz::kSource)); });
  if (!pose) return 0;
  pose->Check();
  const Json again = ParseJson(PoseToJson(*pose).dump(), "written");
  SLEIGHT_ASSERT(PoseFromJson(JsonView(again, "written")) == *pose,
                 "a pose reads back as written");
  return 0;
}
