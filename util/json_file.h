// JSON files with errors that name the file, the line and the offending key.
// Every on-disk JSON format of ours carries {"format": NAME, "version": N}.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sleight {

using Json = nlohmann::ordered_json;

// Parses a JSON file; a FileError gives the path and line on a syntax error.
Json ReadJsonFile(const std::string& path);
// The same for text already in memory; `source` names it in errors.
// Arrays and objects nested deeper than kMaxJsonDepth are refused: copying,
// printing or comparing such a value recurses once per level.
Json ParseJson(const std::string& text, const std::string& source);
inline constexpr int kMaxJsonDepth = 256;

// Writes pretty JSON atomically (temporary file, then rename).
void WriteJsonFile(const std::string& path, const Json& json);

// Read-only, checked access to part of a parsed file. Every failure is a
// FileError "FILE: key 'a.b': what is wrong".
class JsonView {
 public:
  JsonView(const Json& json, std::string file, std::string key_path = "");

  bool Has(const std::string& key) const;
  JsonView At(const std::string& key) const;  // the key must exist
  std::optional<JsonView> Find(const std::string& key) const;
  std::vector<std::pair<std::string, JsonView>> Items() const;  // of an object
  std::vector<JsonView> Elements() const;                       // of an array

  bool IsObject() const { return json_->is_object(); }
  double Number() const;  // a finite number
  double NumberIn(double lo, double hi) const;
  int Int() const;
  int IntIn(int lo, int hi) const;
  int64_t Int64In(int64_t lo, int64_t hi) const;  // counts and sizes beyond int
  bool Bool() const;
  std::string String() const;
  std::vector<double> Numbers(size_t count) const;  // an array of `count` numbers

  // Checks {"format": format, "version": v} with 1 <= v <= max_version; returns v.
  int CheckFormat(const std::string& format, int max_version) const;
  // Fails on any key of this object not in `allowed`.
  void RejectUnknownKeys(const std::vector<std::string>& allowed) const;

  [[noreturn]] void Fail(const std::string& message) const;
  const std::string& file() const { return file_; }
  const std::string& key_path() const { return key_path_; }
  const Json& json() const { return *json_; }

 private:
  const Json* json_;
  std::string file_;
  std::string key_path_;
};

}  // namespace sleight
