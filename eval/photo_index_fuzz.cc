// Fuzz target: a photo folder's index.csv (ParsePhotoIndex), as eval
// letters, eval fit and train --images read it.
#include "eval/photo_index.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto rows = fuzz::Parsed(
      [&] { return ParsePhotoIndex(fuzz::Text(data, size), "folder", fuzz::kSource); });
  if (!rows) return 0;
  for (const PhotoIndexRow& row : *rows) {
    // Joined with the folder, unless the index gives it absolute.
    SLEIGHT_ASSERT(row.path.rfind("folder", 0) == 0 || row.path.rfind('/', 0) == 0,
                   "a photo's path is the folder's");
    for (const std::string* cell :
         {&row.path, &row.label, &row.person, &row.lighting, &row.rep})
      SLEIGHT_ASSERT(cell->find_first_of(",\n") == std::string::npos,
                     "a cell is one cell of one line");
  }
  return 0;
}
