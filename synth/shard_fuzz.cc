// Fuzz target: a shard's manifest, shard-I-of-N.json (ShardManifestFromJson,
// what `sleight synth merge` reads).
#include "synth/generator.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto json = fuzz::JsonInput(data, size);
  if (!json) return 0;
  const auto shard =
      fuzz::Parsed([&] { return ShardManifestFromJson(JsonView(*json, fuzz::kSource)); });
  if (!shard) return 0;
  for (const auto& [index, chunk] : shard->chunks) {
    SLEIGHT_ASSERT(index < shard->total_chunks,
                   "a shard's chunk is one of the database's");
    // Merging reads SHARD/file and writes OUT/file.
    SLEIGHT_ASSERT(!chunk.file.empty() && chunk.file.find('/') == std::string::npos &&
                       chunk.file != "..",
                   "a shard's chunk is a file inside the shard's folder");
  }
  return 0;
}
