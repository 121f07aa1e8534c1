#include "util/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>

#include "util/error.h"

namespace sleight {
namespace fs = std::filesystem;

std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  const std::string stem = p.stem().string();
  const std::string tag =
      ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  return (p.parent_path() / ("." + stem + tag + p.extension().string())).string();
}

namespace {
// Whether a process `pid` runs. A killed process stays a zombie until its
// parent reaps it: that counts as ended.
bool IsRunning(pid_t pid) {
  if (::kill(pid, 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;  // no /proc: trust kill()
  const size_t name_end = line.rfind(')');
  return !(name_end != std::string::npos && name_end + 2 < line.size() &&
           line[name_end + 2] == 'Z');
}
}  // namespace

int RemoveStaleTemporariesOf(const std::string& path) {
  // Once per folder and process: a folder of 10,000 frames is scanned once,
  // not once a frame.
  static std::mutex mutex;
  static std::set<std::string> cleaned;
  // Keyed by the folder as written: another spelling of it is scanned once more,
  // harmlessly.
  const fs::path parent = fs::path(path).parent_path();
  const std::string dir = parent.empty() ? "." : parent.string();
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!cleaned.insert(dir).second) return 0;
  }
  // Not our own pid's: another thread of this run may be writing one (an
  // image writer holds no lock on its temporary).
  return RemoveStaleTemporaries(dir, /*own_pid_is_stale=*/false);
}

int RemoveStaleTemporaries(const std::string& dir, bool own_pid_is_stale) {
  std::error_code ec;
  int removed = 0;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    // TemporaryPathFor's names: ".STEM.tmpPID_COUNTER.EXT".
    const std::string name = entry.path().filename().string();
    const size_t tag = name.rfind(".tmp");
    if (name.empty() || name[0] != '.' || tag == std::string::npos || tag == 0) continue;
    const size_t underscore = name.find('_', tag);
    if (underscore == std::string::npos || underscore == tag + 4) continue;
    const std::string pid_text = name.substr(tag + 4, underscore - tag - 4);
    if (pid_text.find_first_not_of("0123456789") != std::string::npos ||
        pid_text.size() > 9)
      continue;
    // The writer holds a lock on it (WriteFileAtomically) until it is renamed:
    // a lock we can take means no writer, on this host or another sharing the
    // folder. The pid covers the instant between its creation and locking;
    // our own pid is a killed run's in a container, where every run is pid 1.
    const pid_t pid = pid_t(std::stol(pid_text));
    if (pid == ::getpid() ? !own_pid_is_stale : IsRunning(pid)) continue;
    // A temporary folder (".NAME.tmpPID_N.EXT.d": the glTF export's) goes
    // whole; a link goes alone, never what it points to.
    const bool folder = entry.is_directory(ec) && !entry.is_symlink(ec);
    const int fd = ::open(entry.path().c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0)
      removed +=
          folder ? fs::remove_all(entry.path(), ec) > 0 : fs::remove(entry.path(), ec);
    ::close(fd);
  }
  return removed;
}

namespace {

// Where an output really goes: a symbolic link's final target (the link
// stays a link), else the path itself.
std::string FollowLinks(const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  for (int hops = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    if (hops == 40)
      throw FileError(path, "cannot write: too many levels of symbolic links");
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) throw FileError(path, "cannot write: " + ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return p.string();
}

// What kind of thing an output path names: nothing yet or a regular file
// (written through a temporary and a rename), or a FIFO, character device
// or socket (written in place: /dev/stdout, a pipe). Anything else is an
// error.
bool WrittenInPlace(const std::string& path, const std::string& shown) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st) || fs::is_regular_file(st)) return false;
  if (fs::is_fifo(st) || fs::is_character_file(st) || fs::is_socket(st)) return true;
  throw FileError(shown, fs::is_directory(st) ? "cannot write: is a folder"
                                              : "cannot write: not a regular file");
}

}  // namespace

void WriteAtomically(const std::string& requested,
                     const std::function<void(const std::string&)>& write) {
  if (requested.empty()) throw FileError(requested, "empty output path");
  // Through a link to its target; never a rename over a device or a FIFO.
  const std::string path = FollowLinks(requested);
  if (WrittenInPlace(path, requested)) {
    write(path);
    return;
  }
  RemoveStaleTemporariesOf(path);  // a killed earlier run's, in this folder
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
    throw FileError(requested, what);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw FileError(requested, "cannot write: " + reason);
  }
}

std::string RenameTarget(const std::string& requested) {
  if (requested.empty()) throw FileError(requested, "empty output path");
  const std::string path = FollowLinks(requested);
  if (WrittenInPlace(path, requested))
    throw FileError(
        requested,
        "cannot write: not a regular file (this writer needs a file it can seek in)");
  return path;
}

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  // The temporary stays locked until it is renamed (the descriptor closes
  // after WriteAtomically), so RemoveStaleTemporaries never takes it.
  int fd = -1;
  struct Closer {
    int& fd;
    ~Closer() {
      if (fd >= 0) ::close(fd);
    }
  } closer{fd};
  WriteAtomically(path, [&](const std::string& tmp) {
    const auto fail = [&] {
      throw FileError(path, std::string("cannot write: ") + std::strerror(errno));
    };
    struct stat st;
    const bool in_place =
        ::stat(tmp.c_str(), &st) == 0 && !S_ISREG(st.st_mode);  // a device or a FIFO
    fd = in_place ? ::open(tmp.c_str(), O_WRONLY | O_CLOEXEC)
                  : ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 || (!in_place && ::flock(fd, LOCK_EX) != 0)) fail();
    for (size_t done = 0; done < bytes.size();) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail();
      done += size_t(n);
    }
    if (!in_place && ::fsync(fd) != 0) fail();
  });
}

std::string ReadFileBytes(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(path, "no such file");
  if (fs::is_directory(path, ec)) throw FileError(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, std::string("cannot read: ") + std::strerror(errno));
  std::string bytes((std::istreambuf_iterator<char>(in)),
                    std::istreambuf_iterator<char>());
  if (in.bad()) throw FileError(path, "read error");
  return bytes;
}

namespace {
// Creates and removes a file in `folder`: the permission bits alone do not
// say whether a file can be made there (root passes every access() check,
// /proc and read-only mounts refuse anyway). Failures name `output`.
void ProbeFolder(const fs::path& folder, const std::string& output) {
  static std::atomic<int> counter{0};
  const fs::path probe = folder / (".sleight-probe-" + std::to_string(::getpid()) + "-" +
                                   std::to_string(counter++));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int error = errno;
    if (error == EACCES || error == EPERM)
      throw FileError(output,
                      "cannot write: folder " + folder.string() + " is not writable");
    throw FileError(output, "cannot write in folder " + folder.string() + ": " +
                                std::strerror(error));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}
}  // namespace

void CheckWritable(const std::string& requested) {
  if (requested.empty()) throw FileError(requested, "empty output path");
  const std::string path = FollowLinks(requested);
  if (WrittenInPlace(path, requested)) {
    if (::access(path.c_str(), W_OK) != 0)
      throw FileError(requested, "cannot write: permission denied");
    return;
  }
  fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    throw FileError(path, "cannot write: folder " + parent.string() + " does not exist");
  if (fs::is_directory(path, ec)) throw FileError(path, "cannot write: is a folder");
  ProbeFolder(parent, path);
}

void CheckWritableFolder(const std::string& requested) {
  if (requested.empty()) throw FileError(requested, "empty output path");
  const std::string path = FollowLinks(requested);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    CheckWritable(
        requested);  // made by the command: its parent must exist and take a new entry
    return;
  }
  if (!fs::is_directory(path, ec))
    throw FileError(requested, "exists and is not a folder");
  ProbeFolder(path, requested);
}

FolderLock::FolderLock(const std::string& dir, const std::string& name) {
  const std::string path = (fs::path(dir) / name).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw FileError(
        dir, std::string("cannot take the folder's lock: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = {0};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    std::string pid = n > 0 ? std::string(holder, size_t(n)) : "";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    ::close(fd_);
    fd_ = -1;
    throw FileError(
        dir, "another run" + (pid.empty() ? std::string() : " (pid " + pid + ")") +
                 " is writing this folder; wait for it to finish, or use another folder");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The pid is for the message only: the lock holds without it.
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace sleight
