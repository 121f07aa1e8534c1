// Fuzz target: a BVH file (ParseBvh), then its poses for the default right
// hand (PosesFromBvh, as a replayed export). What it accepts reads back
// from what BvhText writes.
#include "anim/export.h"
#include "models/rig_loader.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  static const HandRig rig = LoadDefaultRig(Side::kRight);
  const auto motion =
      fuzz::Parsed([&] { return ParseBvh(fuzz::Text(data, size), fuzz::kSource); });
  if (!motion) return 0;
  const BvhMotion back = ParseBvh(BvhText(*motion), "written");
  SLEIGHT_ASSERT(back.joints.size() == motion->joints.size() &&
                     back.frames.size() == motion->frames.size(),
                 "a BVH reads back as written");
  fuzz::Parsed([&] { return PosesFromBvh(rig, HandShape{}, *motion, fuzz::kSource); });
  return 0;
}
