// What fuzz targets (FOLDER/NAME_fuzz.cc, registered by sleight_add_fuzzer
// in cmake/sleight.cmake) share: libFuzzer's entry point and the one
// outcome besides success that a parser may have on any input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "util/error.h"
#include "util/json_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace sleight::fuzz {

// The name errors give the input.
inline constexpr const char* kSource = "fuzz-input";

inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs parse(): its value, or nothing if it rejected the input with a
// FileError (the correct answer to a bad file: one line naming it). Any
// other exception escapes and libFuzzer reports it as a crash: bad_alloc or
// length_error from a size read off the input, nlohmann's type_error from an
// unchecked key, an OptionError that names no file.
template <typename Parse>
auto Parsed(Parse&& parse) -> std::optional<decltype(parse())> {
  try {
    return parse();
  } catch (const FileError&) {
    return std::nullopt;
  }
}

// The input as JSON (ParseJson, as every reader of ours), or nothing if it is malformed.
inline std::optional<Json> JsonInput(const uint8_t* data, size_t size) {
  return Parsed([&] { return ParseJson(Text(data, size), kSource); });
}

}  // namespace sleight::fuzz
