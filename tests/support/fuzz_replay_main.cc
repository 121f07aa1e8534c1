// The main of a fuzz target in a build without libFuzzer (gcc): runs the
// target once on every file of the folders or files given, as libFuzzer does
// with file arguments. A crash, or an exception that escapes the target, fails.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/fuzz.h"

namespace {
namespace fs = std::filesystem;

std::vector<fs::path> Inputs(const fs::path& arg) {
  if (!fs::is_directory(arg)) return {arg};
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(arg))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

int main(int argc, char** argv) {
  long runs = 0;
  for (int i = 1; i < argc; ++i) {
    for (const fs::path& file : Inputs(argv[i])) {
      std::printf("%s\n", file.c_str());
      std::fflush(stdout);
      const std::string bytes = Bytes(file);
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()),
                             bytes.size());
      ++runs;
    }
  }
  std::printf("%ld inputs, no crash\n", runs);
  return runs > 0 ? 0 : 1;  // an empty corpus is a mistake in the test
}
