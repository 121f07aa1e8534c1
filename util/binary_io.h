// Little-endian binary fields for our file formats (the model and its
// classifier through streams, the database's chunks in memory): a short read
// is a FileError naming the file and what it holds.
#pragma once

#include <cstring>
#include <istream>
#include <ostream>
#include <string>
#include <utility>

#include "util/error.h"

namespace sleight {

template <typename T>
void PutBinary(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T GetBinary(std::istream& in, const std::string& source, const char* what) {
  T value{};
  if (!in.read(reinterpret_cast<char*>(&value), sizeof(T)))
    throw FileError(source, std::string("truncated ") + what);
  return value;
}

template <typename T>
void AppendBinary(std::string* out, const T& value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// Reads fields from bytes[0, end) of a file's bytes held in memory; reading
// past `end` is a FileError "truncated WHAT" naming `source`.
class BinaryCursor {
 public:
  BinaryCursor(const std::string& bytes, size_t end, std::string source, std::string what)
      : bytes_(bytes), end_(end), source_(std::move(source)), what_(std::move(what)) {}
  template <typename T>
  T Get() {
    T value;
    std::memcpy(&value, Take(sizeof(T)), sizeof(T));
    return value;
  }
  // The next n bytes, in place.
  const char* Take(size_t n) {
    if (n > end_ - pos_) throw FileError(source_, "truncated " + what_);
    const char* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& bytes_;
  size_t end_;
  std::string source_, what_;
  size_t pos_ = 0;
};

}  // namespace sleight
