// Fuzz target: the classifier's part of a model file (Classifier::Read).
// What it accepts answers a query without failing, and reads back from
// what Write writes.
#include <sstream>

#include "tests/support/fuzz.h"
#include "track/classifier.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  std::istringstream in(fuzz::Text(data, size));
  const auto classifier =
      fuzz::Parsed([&] { return Classifier::Read(in, fuzz::kSource); });
  if (!classifier) return 0;
  const Prediction p =
      classifier->Predict(std::vector<float>(classifier->dimension(), 0.5f));
  SLEIGHT_ASSERT(p.sample >= 0 && p.sample < classifier->size(),
                 "a query finds a training sample");
  std::stringstream out;
  classifier->Write(out);
  SLEIGHT_ASSERT(Classifier::Read(out, "written").size() == classifier->size(),
                 "a classifier reads back");
  return 0;
}
