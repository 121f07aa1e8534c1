#include "util/tar_writer.h"

#include <array>
#include <cstdio>
#include <cstring>

#include "util/error.h"

namespace sleight {
namespace {

constexpr size_t kBlock = 512;

// An octal field of `width` bytes: width - 1 digits and a NUL.
void PutOctal(char* field, size_t width, unsigned long long value) {
  std::snprintf(field, width, "%0*llo", int(width - 1), value);
}

void Pad(std::ostream* out, size_t written) {
  static const std::array<char, kBlock> zeros{};
  if (const size_t rest = written % kBlock)
    out->write(zeros.data(), std::streamsize(kBlock - rest));
}

}  // namespace

void TarWriter::Add(const std::string& name, std::string_view bytes) {
  if (name.empty() || name.size() > 100 || name[0] == '/' ||
      name.find("..") != std::string::npos)
    throw OptionError("tar: a file name must be a relative path of 1..100 bytes, got '" +
                      name + "'");
  std::array<char, kBlock> header{};
  std::memcpy(header.data(), name.data(), name.size());  // name[100]
  PutOctal(&header[100], 8, 0644);                       // mode
  PutOctal(&header[108], 8, 0);                          // uid
  PutOctal(&header[116], 8, 0);                          // gid
  PutOctal(&header[124], 12, bytes.size());              // size
  PutOctal(&header[136], 12, 0);                         // mtime
  header[156] = '0';                                     // a regular file
  std::memcpy(&header[257], "ustar", 6);                 // magic, with its NUL
  std::memcpy(&header[263], "00", 2);                    // version
  // The checksum is the byte sum with its own field read as spaces.
  std::memset(&header[148], ' ', 8);
  unsigned sum = 0;
  for (char c : header) sum += static_cast<unsigned char>(c);
  std::snprintf(&header[148], 8, "%06o",
                sum);  // six digits, NUL, then the space left there
  out_->write(header.data(), std::streamsize(kBlock));
  out_->write(bytes.data(), std::streamsize(bytes.size()));
  Pad(out_, bytes.size());
}

void TarWriter::Finish() {
  static const std::array<char, 2 * kBlock> zeros{};
  out_->write(zeros.data(), std::streamsize(zeros.size()));
}

}  // namespace sleight
