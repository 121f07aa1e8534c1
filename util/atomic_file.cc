#include "util/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "util/error.h"

namespace sleight {
namespace fs = std::filesystem;

std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  const std::string stem = p.stem().string();
  const std::string tag = ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  return (p.parent_path() / ("." + stem + tag + p.extension().string())).string();
}

void WriteAtomically(const std::string& path,
                     const std::function<void(const std::string&)>& write) {
  if (path.empty()) throw FileError(path, "empty output path");
  const std::string tmp = TemporaryPathFor(path);
  try {
    write(tmp);
  } catch (const FileError& e) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    if (e.path() != tmp) throw;
    // Report the destination, not the temporary name.
    std::string what = e.what();
    const std::string prefix = tmp + ": ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    throw FileError(path, what);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw FileError(path, "cannot write: " + reason);
  }
}

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  WriteAtomically(path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw FileError(path, std::string("cannot write: ") + std::strerror(errno));
    const size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
    const bool flushed = std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
    const int saved_errno = errno;
    std::fclose(f);
    if (written != bytes.size() || !flushed)
      throw FileError(path, std::string("cannot write: ") + std::strerror(saved_errno));
  });
}

std::string ReadFileBytes(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(path, "no such file");
  if (fs::is_directory(path, ec)) throw FileError(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, std::string("cannot read: ") + std::strerror(errno));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FileError(path, "read error");
  return bytes;
}

void CheckWritable(const std::string& path) {
  if (path.empty()) throw FileError(path, "empty output path");
  fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    throw FileError(path, "cannot write: folder " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK) != 0)
    throw FileError(path, "cannot write: folder " + parent.string() + " is not writable");
  if (fs::is_directory(path, ec)) throw FileError(path, "cannot write: is a folder");
}

}  // namespace sleight
