// Fuzz target: a sequence's truth file, --truth (SequenceTruthFromJson).
// What it accepts passes the shape's and every pose's checks.
#include "synth/sequence.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto json = fuzz::JsonInput(data, size);
  if (!json) return 0;
  const auto truth =
      fuzz::Parsed([&] { return SequenceTruthFromJson(JsonView(*json, fuzz::kSource)); });
  if (!truth) return 0;
  truth->shape.Check();
  for (const SequenceFrame& f : truth->frames) f.pose.Check();
  return 0;
}
