#include "util/error.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>

namespace sleight {

namespace {
bool IsWordChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}
}  // namespace

OptionError OptionError::Needs(const std::string& field, const std::string& other,
                               const std::string& why) {
  return OptionError(field, " needs " + other + (why.empty() ? "" : ", " + why), {other},
                     0);
}

OptionError OptionError::Renamed(
    const std::function<std::string(const std::string&)>& name) const {
  if (field_.empty() && mentions_.empty()) return *this;
  auto renamed = [&](const std::string& field) {
    std::string to = name(field);
    return to.empty() ? field : to;
  };
  std::string rest = rest_;
  std::vector<std::string> mentions;
  for (const std::string& mention : mentions_) {
    const std::string to = renamed(mention);
    mentions.push_back(to);
    for (size_t at = rest.find(mention); at != std::string::npos;
         at = rest.find(mention, at + 1)) {
      const size_t end = at + mention.size();
      if ((at > 0 && IsWordChar(rest[at - 1])) ||
          (end < rest.size() && IsWordChar(rest[end])))
        continue;
      rest.replace(at, mention.size(), to);
      break;
    }
  }
  return OptionError(field_.empty() ? field_ : renamed(field_), rest, std::move(mentions),
                     0);
}

void RenamingFields(const FieldNames& names, const std::function<void()>& body) {
  try {
    body();
  } catch (const OptionError& e) {
    throw e.Renamed([&](const std::string& field) {
      for (const auto& [f, name] : names)
        if (f == field) return name;
      return std::string();
    });
  }
}

void WithinField(const std::string& outer, const std::function<void()>& body) {
  try {
    body();
  } catch (const OptionError& e) {
    if (e.field().empty() && e.mentions().empty())
      throw OptionError(outer + ": " + e.what());
    throw e.Renamed([&](const std::string& field) { return outer + "." + field; });
  }
}

void AssertFail(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "sleight: internal error at %s:%d: %s (%s)\n", file, line, msg,
               expr);
  std::abort();
}

}  // namespace sleight
