// Fuzz target: a labels file, --labels (ParseLabels): one label or "-" a line.
#include "tests/support/fuzz.h"
#include "track/tracker.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto labels =
      fuzz::Parsed([&] { return ParseLabels(fuzz::Text(data, size), fuzz::kSource); });
  if (!labels) return 0;
  SLEIGHT_ASSERT(!labels->empty(), "a labels file has labels");
  for (const std::string& label : *labels)
    SLEIGHT_ASSERT(label.find('\n') == std::string::npos, "a label is one line");
  return 0;
}
