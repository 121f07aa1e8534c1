// Fuzz target: a pose library file (PoseLibrary::FromJson), alone and merged
// with the built-in library as --library does (LoadPoseLibrary). What it
// accepts reads back from what ToJson writes.
#include "models/pose_library.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto json = fuzz::JsonInput(data, size);
  if (!json) return 0;
  const JsonView root(*json, fuzz::kSource);
  fuzz::Parsed([&] { return PoseLibrary::FromJson(root, /*check_references=*/true); });
  const auto library = fuzz::Parsed([&] { return PoseLibrary::FromJson(root, false); });
  if (!library) return 0;
  for (const LibraryPose& e : library->entries()) e.pose.Check();
  const Json again = ParseJson(library->ToJson().dump(), "written");
  const PoseLibrary back = PoseLibrary::FromJson(JsonView(again, "written"), false);
  SLEIGHT_ASSERT(back.entries().size() == library->entries().size(),
                 "a library reads back as written");
  fuzz::Parsed([&] {
    PoseLibrary merged = PoseLibrary::Builtin();
    merged.Merge(*library);
    merged.CheckReferences(fuzz::kSource);
    return merged.entries().size();
  });
  return 0;
}
