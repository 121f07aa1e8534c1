// A POSIX ustar archive (the WebDataset shard format: a plain tar whose
// files share a key before their first dot, "000000012.grey.png"). Regular
// files only, with fixed owner, mode and time, so that the same files give
// the same bytes.
#pragma once

#include <ostream>
#include <string>
#include <string_view>

namespace sleight {

class TarWriter {
 public:
  // Writes to `out`, which must outlive the writer.
  explicit TarWriter(std::ostream* out) : out_(out) {}
  // One file; `name` is at most 100 bytes (OptionError otherwise), a
  // relative path without "..".
  void Add(const std::string& name, std::string_view bytes);
  // The two zero blocks that end an archive.
  void Finish();

 private:
  std::ostream* out_;
};

}  // namespace sleight
