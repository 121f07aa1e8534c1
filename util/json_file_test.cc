#include "util/json_file.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight {
namespace {

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir("json") + "/" + name;
  WriteFileAtomically(path, text);
  return path;
}

using testing::ErrorOf;

TEST(JsonFile, MalformedJsonNamesFileAndLine) {
  const std::string path = WriteText("bad.json", "{\n  \"a\": 1,\n  \"b\": ]\n}\n");
  const std::string error = ErrorOf([&] { ReadJsonFile(path); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("line 3"), std::string::npos) << error;
}

TEST(JsonFile, NumberBeyondADoubleNamesFileAndLine) {
  // Found by models/pose_fuzz: nlohmann throws out_of_range, not parse_error.
  const std::string path = WriteText("big.json", "{\n  \"a\": 1,\n  \"b\": 1e400\n}\n");
  const std::string error = ErrorOf([&] { ReadJsonFile(path); });
  EXPECT_NE(
      error.find(path + ": line 3: malformed JSON (number overflow parsing '1e400')"),
      std::string::npos)
      << error;
}

TEST(JsonFile, DeepNestingIsRefusedBeforeItOverflowsTheStack) {
  // Found by review, crashed every reader that copies a value (a database's
  // "generator"): 100,000 levels in a 200 KB file overflowed the stack.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string path =
      WriteText("deep.json", "{\"a\": \"[[[\",\n \"b\": " + deep + "}\n");
  EXPECT_NE(ErrorOf([&] {
              ReadJsonFile(path);
            }).find(path + ": line 2: nested deeper than 256 levels"),
            std::string::npos);
  const std::string ok =
      std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_EQ(ParseJson(ok, "ok.json").dump(), ok);
}

TEST(JsonFile, DuplicateKeysAreRefusedWithTheirLine) {
  // Found by the hostile run (#18 item 8): a profile with "hand" twice was
  // read as whichever came last.
  const std::string path = WriteText(
      "dup.json",
      "{\n  \"hand\": \"left\",\n  \"x\": {\"hand\": 1},\n  \"hand\": \"right\"\n}\n");
  EXPECT_NE(
      ErrorOf([&] { ReadJsonFile(path); }).find(path + ": line 4: duplicate key 'hand'"),
      std::string::npos)
      << ErrorOf([&] { ReadJsonFile(path); });
  // The same key in different objects, and in objects side by side, is fine.
  EXPECT_EQ(ParseJson("{\"a\": {\"a\": 1}, \"b\": [{\"a\": 1}, {\"a\": 2}]}",
                      "ok.json")["b"][1]["a"],
            2);
  EXPECT_NE(ErrorOf([] {
              ParseJson("[{\"a\": 1, \"b\": 2, \"a\": 3}]", "arr.json");
            }).find("duplicate key 'a'"),
            std::string::npos);
}

TEST(JsonFile, MissingFileIsAFileError) {
  EXPECT_NE(ErrorOf([] { ReadJsonFile("/nonexistent/x.json"); }).find("no such file"),
            std::string::npos);
}

TEST(JsonView, ErrorsNameTheKeyPath) {
  const Json json =
      Json::parse(R"({"format": "f", "version": 1, "o": {"x": "str", "y": 5}})");
  const JsonView root(json, "file.json");
  EXPECT_NE(ErrorOf([&] {
              root.At("o").At("x").Number();
            }).find("key 'o.x': expected a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { root.At("o").At("y").NumberIn(0, 1); }).find("key 'o.y'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { root.At("o").At("z"); }).find("key 'o.z': missing"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              root.At("o").RejectUnknownKeys({"x"});
            }).find("key 'o.y': unknown key"),
            std::string::npos);
}

TEST(JsonView, CheckFormatRejectsOtherFormatsAndVersions) {
  const Json json = Json::parse(R"({"format": "sleight-pose", "version": 7})");
  const JsonView root(json, "p.json");
  EXPECT_NE(ErrorOf([&] {
              root.CheckFormat("sleight-shape", 1);
            }).find("expected \"sleight-shape\""),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              root.CheckFormat("sleight-pose", 1);
            }).find("version 7 is not supported"),
            std::string::npos);
  EXPECT_EQ(root.CheckFormat("sleight-pose", 7), 7);
}

TEST(JsonView, NumbersChecksCountAndFiniteness) {
  const Json json = Json::parse(R"({"a": [1, 2], "b": [1, 2, 3]})");
  const JsonView root(json, "v.json");
  EXPECT_NE(ErrorOf([&] { root.At("a").Numbers(3); }).find("array of 3 numbers"),
            std::string::npos);
  EXPECT_EQ(root.At("b").Numbers(3), (std::vector<double>{1, 2, 3}));
}

}  // namespace
}  // namespace sleight
