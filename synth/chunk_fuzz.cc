// Fuzz target: a database chunk, chunk-NNNNNN.bin (DecodeChunk). The input's
// last four bytes are replaced by the CRC-32 of the others, as a writer
// would, so that mutations reach the decoder instead of the CRC check.
#include <cmath>

#include "synth/database.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  std::string bytes = fuzz::Text(data, size);
  if (bytes.size() >= 4) {
    const uint32_t crc = Crc32(bytes.substr(0, bytes.size() - 4));
    bytes.replace(bytes.size() - 4, 4, reinterpret_cast<const char*>(&crc), 4);
  }
  fuzz::Parsed([&] { return DecodeChunk(bytes, fuzz::kSource, /*with_images=*/false); });
  const auto samples = fuzz::Parsed([&] { return DecodeChunk(bytes, fuzz::kSource); });
  if (!samples || samples->empty()) return 0;
  const int width = (*samples)[0].grey.width, height = (*samples)[0].grey.height;
  for (const Sample& s : *samples) {
    SLEIGHT_ASSERT(
        s.grey.width == width && s.mask.width == width && s.mask.height == height,
        "a chunk's images are all of one size");
    for (double v : s.params.ToValues())
      SLEIGHT_ASSERT(std::isfinite(v), "a sample's values are finite");
  }
  const std::vector<Sample> back =
      DecodeChunk(EncodeChunk(*samples, width, height), "written");
  SLEIGHT_ASSERT(back.size() == samples->size(), "a chunk reads back as written");
  return 0;
}
