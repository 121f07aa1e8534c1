// An option that is one of a fixed set of choices: an enum class and the
// names the CLI, Python and files use for it, in one table per enum, e.g.
//   constexpr NamedChoice<Codec> kCodecs[] = {{Codec::kH264, "h264"}, ...};
// read with ParseChoice and written with ChoiceName.
#pragma once

#include <span>
#include <string>

#include "util/error.h"

namespace sleight {

template <typename E>
struct NamedChoice {
  E value;
  const char* name;
};

// The choice named `name`; otherwise an OptionError naming `field` and the
// choices: "method: expected tree, nearest or hnsw, got 'svm'".
template <typename E>
E ParseChoice(std::span<const NamedChoice<E>> choices, const std::string& name,
              const char* field) {
  std::string expected;
  for (size_t i = 0; i < choices.size(); ++i) {
    if (name == choices[i].name) return choices[i].value;
    expected += (i == 0                    ? ""
                 : i + 1 == choices.size() ? " or "
                                           : ", ") +
                std::string(choices[i].name);
  }
  throw OptionError(field, "expected " + expected + ", got '" + name + "'");
}

// The name of `value` ("?" for a value not in the table, which is a bug).
template <typename E>
const char* ChoiceName(std::span<const NamedChoice<E>> choices, E value) {
  for (const NamedChoice<E>& c : choices)
    if (c.value == value) return c.name;
  return "?";
}

}  // namespace sleight
