// Fuzz target: a database's manifest.json (DatabaseManifest::FromJson). What
// it accepts reads back from what ToJson writes.
#include "synth/database.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto json = fuzz::JsonInput(data, size);
  if (!json) return 0;
  const auto manifest = fuzz::Parsed(
      [&] { return DatabaseManifest::FromJson(JsonView(*json, fuzz::kSource)); });
  if (!manifest) return 0;
  for (const ChunkInfo& chunk : manifest->chunks)
    SLEIGHT_ASSERT(!chunk.file.empty() && chunk.file.find('/') == std::string::npos &&
                       chunk.file != "..",
                   "a chunk is a file inside the database folder");
  const Json again = ParseJson(manifest->ToJson().dump(), "written");
  const DatabaseManifest back = DatabaseManifest::FromJson(JsonView(again, "written"));
  SLEIGHT_ASSERT(
      back.chunks.size() == manifest->chunks.size() && back.samples == manifest->samples,
      "a manifest reads back as written");
  return 0;
}
