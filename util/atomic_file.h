// Writing files so that a reader never sees half of one: write a temporary
// file beside the destination, then rename it over the destination.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace sleight {

// A temporary path in the destination's folder that keeps the destination's
// extension (image writers choose the format by it).
std::string TemporaryPathFor(const std::string& path);

// Removes the temporary files of WriteFileAtomically in `dir` that a killed
// process left: those no writer holds locked (and whose pid, in the name,
// runs no other process here), and their temporary folders (".NAME.tmp
// PID_N.EXT.d"). Returns how many. A resumed job calls it on its output
// folder; every command that writes a file calls it on the file's folder.
// With `own_pid_is_stale` false, never those named with this process's pid.
int RemoveStaleTemporaries(const std::string& dir, bool own_pid_is_stale = true);
// The stale temporaries in `path`'s folder, the first time this process
// writes there: WriteAtomically and every other writer of ours call it
// before writing, so a killed run's leftovers go with the next run's output.
int RemoveStaleTemporariesOf(const std::string& path);

// Calls write(tmp_path) and renames tmp_path to path. If write throws, or the
// rename fails, the temporary file is removed and a FileError names `path`.
// A symbolic link is written through, to its target (the link stays); a
// FIFO, character device or socket (/dev/stdout, a pipe) is written in
// place, write(path) with no rename; a folder or other non-regular file is
// a FileError. Nothing is ever renamed over anything but a regular file.
void WriteAtomically(const std::string& path,
                     const std::function<void(const std::string& tmp_path)>& write);

// For writers that make their own temporary (a video encoder): the regular
// file a rename must replace to write `path`, its symbolic links followed
// (they stay). FileError for a folder, and for a FIFO, device or socket,
// which cannot take a rename and where a seeking writer cannot write.
std::string RenameTarget(const std::string& path);

// Writes bytes to path atomically; a failure is a FileError naming path.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

// Whole file as bytes; a FileError names the path if it cannot be read.
std::string ReadFileBytes(const std::string& path);

// Throws FileError unless `path` can be created: its folder exists and a
// file can be made there (tried, not read off the permission bits). Checked
// before long work so that it fails early.
void CheckWritable(const std::string& path);
// The same for an output folder: an existing folder must take a new file; a
// new one needs its parent to exist (no command makes missing parents).
void CheckWritableFolder(const std::string& path);

// An exclusive hold on a folder for one job (flock on DIR/NAME, which
// stays, with the holder's pid in it): a second job that asks for the same
// lock while the first runs gets a FileError naming the folder and that
// pid. The kernel lets go when the process ends, however it ends.
class FolderLock {
 public:
  FolderLock(const std::string& dir, const std::string& name);
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  int fd_ = -1;
};

}  // namespace sleight
