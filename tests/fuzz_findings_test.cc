// End-to-end: the inputs the fuzz targets found (or review added) that once
// crashed a parser, escaped without naming the file or cost gigabytes, given
// to the command a user runs. Each gets one error line naming the file and
// exit 1. The inputs are the corpus files themselves (FOLDER/fuzz_corpus).
#include <gtest/gtest.h>

#include <filesystem>

#include "models/rig_loader.h"
#include "synth/database.h"
#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/json_file.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

std::string Corpus(const std::string& path) {
  return std::string(SLEIGHT_SOURCE_DIR) + "/" + path;
}

void ExpectOneLine(const std::string& args, const std::string& mentions) {
  SCOPED_TRACE(args);
  const testing::Outcome o = testing::Sleight(args);
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  EXPECT_NE(o.output.find(mentions), std::string::npos) << o.output;
}

// A database folder holding `chunk` (its CRC put right, as the fuzz target
// does) and a manifest that lists it with its true size and CRC, so that the
// reader gets as far as decoding it.
std::string DatabaseWith(const std::string& chunk_path) {
  std::string bytes = ReadFileBytes(chunk_path);
  const uint32_t crc = Crc32(bytes.substr(0, bytes.size() - 4));
  bytes.replace(bytes.size() - 4, 4, reinterpret_cast<const char*>(&crc), 4);
  const std::string dir = testing::TempDir("findings-db");
  WriteFileAtomically(dir + "/chunk-000000.bin", bytes);
  DatabaseManifest m;
  m.width = m.height = 32;  // the corpus chunks' size
  m.labels = {"a"};
  m.views = {{0, 0}};
  m.samples = 4;
  m.generator = Json::object();
  m.chunks = {{"chunk-000000.bin", 4, Crc32(bytes), long(bytes.size())}};
  WriteJsonFile(dir + "/manifest.json", m.ToJson());
  return dir;
}

std::string FolderWith(const std::string& name, const std::string& source) {
  const std::string dir = testing::TempDir("findings");
  fs::copy_file(source, dir + "/" + name);
  return dir;
}

TEST(FuzzFindings, JsonFilesNameTheFileAndLine) {
  const std::string out = testing::TempDir("findings-out") + "/x.png";
  const std::string pose = Corpus("models/fuzz_corpus/pose/crash-number-overflow.json");
  ExpectOneLine("render --pose " + pose + " --out " + out,
                pose + ": line 5: malformed JSON (number overflow parsing '1e400')");
  const std::string mapping = Corpus(
      "models/fuzz_corpus/rig_mapping/crash-number-overflow-before-syntax-error.json");
  ExpectOneLine("render --rig " + DefaultRigPath(Side::kRight) + " --rig-mapping " +
                    mapping + " --out " + out,
                mapping + ": line 1: malformed JSON");
  const std::string deep = testing::TempDir("findings") + "/deep.json";
  WriteFileAtomically(deep, std::string(100000, '[') + std::string(100000, ']'));
  ExpectOneLine("render --pose " + deep + " --out " + out,
                deep + ": line 1: nested deeper than 256 levels");
}

TEST(FuzzFindings, DatabaseManifestsShardsAndChunks) {
  const std::string out = testing::TempDir("findings-out");
  std::string db =
      FolderWith("manifest.json",
                 Corpus("synth/fuzz_corpus/manifest/crash-bytes-not-a-number.json"));
  ExpectOneLine("synth sheet " + db + " --out " + out + "/s.png",
                "key 'chunks[2].bytes': expected an integer");
  std::string part = FolderWith(
      "shard-1-of-3.json", Corpus("synth/fuzz_corpus/shard/bad-crc32-a-string.json"));
  ExpectOneLine("synth merge " + part + " --out " + out + "/m1",
                "key 'chunks[0].crc32': expected an integer");
  part = FolderWith("shard-1-of-3.json",
                    Corpus("synth/fuzz_corpus/shard/bad-chunk-outside-the-folder.json"));
  ExpectOneLine("synth merge " + part + " --out " + out + "/m2",
                "key 'chunks[0].file': must be a file name inside the database folder");
  EXPECT_FALSE(fs::exists(out + "/m2"));
  db = DatabaseWith(Corpus("synth/fuzz_corpus/chunk/crash-oom-sample-count.bin"));
  ExpectOneLine("synth sheet " + db + " --out " + out + "/s.png",
                "chunk-000000.bin: corrupt chunk (");
  db = DatabaseWith(Corpus("synth/fuzz_corpus/chunk/crash-infinite-value.bin"));
  ExpectOneLine("synth sheet " + db + " --out " + out + "/s.png",
                "chunk-000000.bin: corrupt chunk (a non-finite sample value)");
}

}  // namespace
}  // namespace sleight
