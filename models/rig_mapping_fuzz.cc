// Fuzz target: a rig mapping file (--rig-mapping, RigMappingFromJson).
#include "models/rig_loader.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto json = fuzz::JsonInput(data, size);
  if (!json) return 0;
  const auto mapping =
      fuzz::Parsed([&] { return RigMappingFromJson(JsonView(*json, fuzz::kSource)); });
  if (!mapping) return 0;
  for (const auto& [joint, node] : mapping->node_by_joint)
    SLEIGHT_ASSERT(joint >= 0 && joint < kNumJoints, "a mapped joint is one of ours");
  return 0;
}
