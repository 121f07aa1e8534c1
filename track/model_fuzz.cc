// Fuzz target: a model file, model.bin (TrackModel::FromBytes). The input's
// last four bytes are replaced by the CRC-32 of the others, as a writer
// would, so that mutations reach the parser instead of the CRC check. What
// it accepts has valid feature options and answers a query with one of its
// labels.
#include "synth/database.h"
#include "tests/support/fuzz.h"
#include "track/model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  std::string bytes = fuzz::Text(data, size);
  if (bytes.size() >= 4) {
    const uint32_t crc = Crc32(bytes.substr(0, bytes.size() - 4));
    bytes.replace(bytes.size() - 4, 4, reinterpret_cast<const char*>(&crc), 4);
  }
  const auto model =
      fuzz::Parsed([&] { return TrackModel::FromBytes(bytes, fuzz::kSource); });
  if (!model) return 0;
  model->features.Check();
  const Prediction p =
      model->classifier.Predict(std::vector<float>(model->features.dimension(), 0.5f));
  SLEIGHT_ASSERT(p.sample >= 0 && p.sample < long(model->samples.size()),
                 "a query finds a training sample");
  SLEIGHT_ASSERT(p.label >= 0 && p.label < int(model->labels.size()),
                 "a query finds one of the labels");
  return 0;
}
