// Fuzz target: a shape file (ShapeFromJson). What it accepts passes
// HandShape::Check and reads back unchanged from what ShapeToJson writes.
#include "models/hand_shape.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto json = fuzz::JsonInput(data, size);
  if (!json) return 0;
  const auto shape =
      fuzz::Parsed([&] { return ShapeFromJson(JsonView(*json, fuzz::kSource)); });
  if (!shape) return 0;
  shape->Check();
  const Json again = ParseJson(ShapeToJson(*shape).dump(), "written");
  SLEIGHT_ASSERT(ShapeFromJson(JsonView(again, "written")) == *shape,
                 "a shape reads back as written");
  return 0;
}
