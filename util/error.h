// The three kinds of failure, kept apart:
//  - a programmer's bug: SLEIGHT_ASSERT aborts with the location;
//  - a user's bad option: OptionError, thrown by an options struct's Check();
//  - a bad file or failed resource: FileError, carrying the path, or
//    ResourceError.
// The CLI turns the last two into one line on stderr and a non-zero exit.
#pragma once

#include <stdexcept>
#include <string>

namespace sleight {

// A bad option or argument value; the message names the option.
class OptionError : public std::runtime_error {
 public:
  explicit OptionError(const std::string& message) : std::runtime_error(message) {}
};

// A file that is missing, unreadable, malformed or unwritable.
class FileError : public std::runtime_error {
 public:
  FileError(const std::string& path, const std::string& message)
      : std::runtime_error(path + ": " + message), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A resource that failed (an OpenGL context, a thread) for a reason outside
// the user's input.
class ResourceError : public std::runtime_error {
 public:
  explicit ResourceError(const std::string& message) : std::runtime_error(message) {}
};

[[noreturn]] void AssertFail(const char* expr, const char* file, int line, const char* msg);

}  // namespace sleight

// Precondition or invariant that only a bug in Sleight can break.
#define SLEIGHT_ASSERT(cond, msg) \
  ((cond) ? (void)0 : ::sleight::AssertFail(#cond, __FILE__, __LINE__, msg))
