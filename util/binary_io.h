// Little-endian binary fields for our file formats (the model and its
// classifier): a short read is a FileError naming the file and what it holds.
#pragma once

#include <istream>
#include <ostream>
#include <string>

#include "util/error.h"

namespace sleight {

template <typename T>
void PutBinary(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T GetBinary(std::istream& in, const std::string& source, const char* what) {
  T value{};
  if (!in.read(reinterpret_cast<char*>(&value), sizeof(T))) throw FileError(source, std::string("truncated ") + what);
  return value;
}

}  // namespace sleight
