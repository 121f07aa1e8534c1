// Fuzz target: a track file, track.json (TrackFromJson). What it accepts
// passes every frame's pose check.
#include "tests/support/fuzz.h"
#include "track/tracker.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto json = fuzz::JsonInput(data, size);
  if (!json) return 0;
  const auto track =
      fuzz::Parsed([&] { return TrackFromJson(JsonView(*json, fuzz::kSource)); });
  if (!track) return 0;
  SLEIGHT_ASSERT(!track->frames.empty(), "a track has frames");
  for (const TrackFrame& f : track->frames) f.pose.Check();
  return 0;
}
