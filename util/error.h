// The three kinds of failure, kept apart:
//  - a programmer's bug: SLEIGHT_ASSERT aborts with the location;
//  - a user's bad option: OptionError, thrown by an options struct's Check();
//  - a bad file or failed resource: FileError, carrying the path, or
//    ResourceError.
// The CLI turns the last two into one line on stderr and a non-zero exit.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sleight {

// A bad option or argument value. A library's Check() names the options
// field it rejects (`field()`, e.g. "familiar_factor"), and its message reads
// "familiar_factor: must be in (0, 100]"; a front end that bound the field to
// a flag or keyword of another name says it in those (`Renamed`): the CLI as
// "--familiar-factor: ...". The text may name other fields (`mentions()`), as
// in "rgb needs profile" or "only with letters_from"; the first whole word
// that is each of them is renamed too.
class OptionError : public std::runtime_error {
 public:
  // A message that names no field, or names it only in its text.
  explicit OptionError(const std::string& message) : std::runtime_error(message) {}
  // "field: message"; `mentions` are other fields named, as words, in `message`.
  OptionError(std::string field, const std::string& message,
              std::vector<std::string> mentions = {})
      : OptionError(std::move(field), ": " + message, std::move(mentions), 0) {}
  // A message naming `fields` as words in its text, with no leading field.
  static OptionError Naming(const std::string& message, std::vector<std::string> fields) {
    return OptionError("", message, std::move(fields), 0);
  }
  // "field needs other, why" (why may be empty): `field` is set only with `other`.
  static OptionError Needs(const std::string& field, const std::string& other,
                           const std::string& why = "");

  const std::string& field() const { return field_; }  // empty if none is named
  const std::vector<std::string>& mentions() const { return mentions_; }
  // The same error with each field named by `name(field)` (the field itself
  // where that returns an empty string).
  OptionError Renamed(const std::function<std::string(const std::string&)>& name) const;

 private:
  OptionError(std::string field, std::string rest, std::vector<std::string> mentions, int)
      : std::runtime_error(field + rest),
        field_(std::move(field)),
        rest_(std::move(rest)),
        mentions_(std::move(mentions)) {}
  std::string field_;
  std::string rest_;  // what follows the field: ": message" or " needs ..."
  std::vector<std::string> mentions_;
};

// Fields and the names a front end gives them: {"majority_window", "--window"}
// (the CLI's flag), {"majority_window", "window"} (a Python keyword).
using FieldNames = std::vector<std::pair<std::string, std::string>>;

// Runs `body`, rethrowing an OptionError with its fields renamed by `names`
// (those not listed kept).
void RenamingFields(const FieldNames& names, const std::function<void()>& body);

// Runs `body`, rethrowing an OptionError of a nested options struct with its
// fields named from the outer one: "variants: ..." in `augment` becomes
// "augment.variants: ...". A message that names no field gets "augment: ".
void WithinField(const std::string& outer, const std::function<void()>& body);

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

[[noreturn]] void AssertFail(const char* expr, const char* file, int line,
                             const char* msg);

}  // namespace sleight

// Precondition or invariant that only a bug in Sleight can break.
#define SLEIGHT_ASSERT(cond, msg) \
  ((cond) ? (void)0 : ::sleight::AssertFail(#cond, __FILE__, __LINE__, msg))
