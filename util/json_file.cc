#include "util/json_file.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>

#include "util/atomic_file.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {

namespace {
int LineOfByte(const std::string& text, size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + byte, '\n'));
}

// The byte where brackets outside strings first nest deeper than `limit`, or npos.
size_t TooDeep(const std::string& text, int limit) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::string::npos;
}

// Where `"key"` occurs for the n-th time (1-based), or the end of the text: a
// duplicate key's line, as near as the parser's callback lets us tell.
size_t NthKeyByte(const std::string& text, const std::string& key, int n) {
  const std::string quoted = "\"" + key + "\"";
  size_t at = 0;
  for (int i = 0; i < n; ++i, ++at) {
    at = text.find(quoted, at);
    if (at == std::string::npos) return text.size();
  }
  return at - 1;
}
}  // namespace

Json ReadJsonFile(const std::string& path) {
  return ParseJson(ReadFileBytes(path), path);
}

Json ParseJson(const std::string& text, const std::string& source) {
  if (const size_t at = TooDeep(text, kMaxJsonDepth); at != std::string::npos)
    throw FileError(source, "line " + std::to_string(LineOfByte(text, at)) +
                                ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                                " levels");
  // Keys seen in each object being parsed, innermost last: a key given twice
  // is an error (nlohmann keeps the last silently, so {"hand": "left",
  // "hand": "right"} would mean whatever the writer put second).
  std::vector<std::set<std::string>> open_objects;
  std::map<std::string, int> key_occurrences;
  const auto refuse_duplicate_keys = [&](int, nlohmann::json::parse_event_t event,
                                         Json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) {
      open_objects.emplace_back();
    } else if (event == Event::object_end) {
      if (!open_objects.empty()) open_objects.pop_back();
    } else if (event == Event::key && !open_objects.empty()) {
      const std::string key = parsed.get<std::string>();
      const int occurrence = ++key_occurrences[key];
      if (!open_objects.back().insert(key).second)
        throw FileError(source, "line " +
                                    std::to_string(LineOfByte(
                                        text, NthKeyByte(text, key, occurrence))) +
                                    ": duplicate key '" + key + "'");
    }
    return true;
  };
  try {
    return Json::parse(text, refuse_duplicate_keys);
  } catch (const nlohmann::json::parse_error& e) {
    const size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    throw FileError(
        source, "line " + std::to_string(LineOfByte(text, byte)) + ": malformed JSON (" +
                    std::string(e.what()).substr(std::string(e.what()).find(':') + 2) +
                    ")");
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond a double ("number overflow parsing '1e400'"): the
    // exception has no position, so the line is where the number first appears.
    const std::string what = e.what(), detail = what.substr(what.find(']') + 2);
    const size_t open = detail.find('\''), close = detail.rfind('\'');
    const size_t at =
        open < close ? text.find(detail.substr(open + 1, close - open - 1)) : 0;
    throw FileError(source, "line " + std::to_string(LineOfByte(text, at)) +
                                ": malformed JSON (" + detail + ")");
  }
}

void WriteJsonFile(const std::string& path, const Json& json) {
  WriteFileAtomically(path, json.dump(2) + "\n");
}

JsonView::JsonView(const Json& json, std::string file, std::string key_path)
    : json_(&json), file_(std::move(file)), key_path_(std::move(key_path)) {}

void JsonView::Fail(const std::string& message) const {
  if (key_path_.empty()) throw FileError(file_, message);
  throw FileError(file_, "key '" + key_path_ + "': " + message);
}

static std::string Join(const std::string& a, const std::string& b) {
  return a.empty() ? b : a + "." + b;
}

bool JsonView::Has(const std::string& key) const {
  return json_->is_object() && json_->contains(key);
}

JsonView JsonView::At(const std::string& key) const {
  if (!json_->is_object()) Fail("expected an object");
  auto it = json_->find(key);
  if (it == json_->end()) JsonView(*json_, file_, Join(key_path_, key)).Fail("missing");
  return JsonView(*it, file_, Join(key_path_, key));
}

std::optional<JsonView> JsonView::Find(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return At(key);
}

std::vector<std::pair<std::string, JsonView>> JsonView::Items() const {
  if (!json_->is_object()) Fail("expected an object");
  std::vector<std::pair<std::string, JsonView>> items;
  for (auto it = json_->begin(); it != json_->end(); ++it)
    items.emplace_back(it.key(), JsonView(it.value(), file_, Join(key_path_, it.key())));
  return items;
}

std::vector<JsonView> JsonView::Elements() const {
  if (!json_->is_array()) Fail("expected an array");
  std::vector<JsonView> elements;
  for (size_t i = 0; i < json_->size(); ++i)
    elements.emplace_back((*json_)[i], file_, key_path_ + "[" + std::to_string(i) + "]");
  return elements;
}

double JsonView::Number() const {
  if (!json_->is_number()) Fail("expected a number");
  const double v = json_->get<double>();
  if (!std::isfinite(v)) Fail("expected a finite number");
  return v;
}

double JsonView::NumberIn(double lo, double hi) const {
  const double v = Number();
  if (v < lo || v > hi)
    Fail("value " + FormatNumber(v) + " is outside [" + FormatNumber(lo) + ", " +
         FormatNumber(hi) + "]");
  return v;
}

int JsonView::Int() const {
  if (!json_->is_number_integer()) Fail("expected an integer");
  const int64_t v = json_->get<int64_t>();
  if (v < INT32_MIN || v > INT32_MAX ||
      (json_->is_number_unsigned() && json_->get<uint64_t>() > INT32_MAX))
    Fail("integer out of range");
  return int(v);
}

int JsonView::IntIn(int lo, int hi) const {
  const int v = Int();
  if (v < lo || v > hi)
    Fail("value " + FormatNumber(v) + " is outside [" + FormatNumber(lo) + ", " +
         FormatNumber(hi) + "]");
  return v;
}

int64_t JsonView::Int64In(int64_t lo, int64_t hi) const {
  if (!json_->is_number_integer()) Fail("expected an integer");
  if (json_->is_number_unsigned() && json_->get<uint64_t>() > uint64_t(INT64_MAX))
    Fail("integer out of range");
  const int64_t v = json_->get<int64_t>();
  if (v < lo || v > hi)
    Fail("value " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]");
  return v;
}

bool JsonView::Bool() const {
  if (!json_->is_boolean()) Fail("expected true or false");
  return json_->get<bool>();
}

std::string JsonView::String() const {
  if (!json_->is_string()) Fail("expected a string");
  return json_->get<std::string>();
}

std::vector<double> JsonView::Numbers(size_t count) const {
  if (!json_->is_array() || json_->size() != count)
    Fail("expected an array of " + std::to_string(count) + " numbers");
  std::vector<double> values;
  for (const JsonView& e : Elements()) values.push_back(e.Number());
  return values;
}

int JsonView::CheckFormat(const std::string& format, int max_version) const {
  if (!json_->is_object()) Fail("expected a JSON object");
  const std::string got = At("format").String();
  if (got != format)
    At("format").Fail("expected \"" + format + "\", got \"" + got + "\"");
  const int version = At("version").Int();
  if (version < 1 || version > max_version)
    At("version").Fail("version " + std::to_string(version) +
                       " is not supported (this build reads 1 to " +
                       std::to_string(max_version) + ")");
  return version;
}

void JsonView::RejectUnknownKeys(const std::vector<std::string>& allowed) const {
  for (const auto& [key, value] : Items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      value.Fail("unknown key");
  }
}

}  // namespace sleight
