#include "synth/database.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {

std::vector<Sample> SomeSamples(int n, int size) {
  std::mt19937 rng(testing::kTestSeed);
  std::vector<Sample> samples(n);
  for (int i = 0; i < n; ++i) {
    Sample& s = samples[i];
    s.params.seed = 1000 + i;
    s.params.label = i % 3;
    s.params.view = i % 5;
    s.params.view_yaw_deg = -40 + i;
    s.params.pose.angle(kIndexPipFlex) = 10.5 * i;
    s.params.shape.finger_length[2] = 1.01;
    s.params.noise_sigma = 0.25 * i;
    s.grey = Image8(size, size, 1);
    s.mask = Image8(size, size, 1);
    for (size_t p = 0; p < s.grey.pixels.size(); ++p) {
      s.grey.pixels[p] = uint8_t(rng());
      s.mask.pixels[p] = (p + i) % 7 == 0 ? 255 : 0;
    }
  }
  return samples;
}

TEST(Database, ChunkRoundTripIsExact) {
  const std::vector<Sample> samples = SomeSamples(7, 24);
  const std::vector<Sample> back = DecodeChunk(EncodeChunk(samples, 24, 24), "chunk");
  ASSERT_EQ(back.size(), samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(back[i].params.seed, samples[i].params.seed);
    EXPECT_EQ(back[i].params.label, samples[i].params.label);
    EXPECT_EQ(back[i].params.view, samples[i].params.view);
    EXPECT_EQ(back[i].params.ToValues(), samples[i].params.ToValues());
    EXPECT_EQ(back[i].grey.pixels, samples[i].grey.pixels);
    EXPECT_EQ(back[i].mask.pixels, samples[i].mask.pixels);
  }
  const std::vector<Sample> params_only =
      DecodeChunk(EncodeChunk(samples, 24, 24), "chunk", false);
  EXPECT_TRUE(params_only[0].grey.empty());
  EXPECT_EQ(params_only[3].params.ToValues(), samples[3].params.ToValues());
}

TEST(Database, CorruptAndTruncatedChunksAreDetected) {
  const std::string bytes = EncodeChunk(SomeSamples(4, 16), 16, 16);
  auto error_of = [](const std::string& b) {
    try {
      DecodeChunk(b, "chunk-000001.bin");
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x40;
  EXPECT_NE(error_of(flipped).find("chunk-000001.bin: corrupt"), std::string::npos);
  EXPECT_NE(error_of(bytes.substr(0, bytes.size() - 100)).find("chunk-000001.bin"),
            std::string::npos);
  EXPECT_NE(error_of(bytes.substr(0, 10)).find("not a Sleight database chunk"),
            std::string::npos);
  EXPECT_NE(error_of("").find("not a Sleight"), std::string::npos);
}

// Found by review: 16 KB of zlib data inflates to 32 MB of 4096x4096 image,
// so a chunk's image size is checked against the manifest's before decoding.
TEST(Database, ChunkOfAnotherImageSizeIsRefusedBeforeDecoding) {
  const std::string bytes = EncodeChunk(SomeSamples(2, 16), 16, 16);
  EXPECT_EQ(DecodeChunk(bytes, "c.bin", true, {16, 16}).size(), 2u);
  EXPECT_NE(testing::ErrorOf([&] {
              DecodeChunk(bytes, "c.bin", true, {64, 64});
            }).find("c.bin: corrupt chunk (16x16 images in a 64x64 database)"),
            std::string::npos);
}

TEST(Database, ManifestJsonRoundTripAndChecks) {
  DatabaseManifest m;
  m.labels = {"a", "b"};
  m.views = {{-40, 0}, {40, 0}};
  m.samples = 10;
  m.chunk_size = 8;
  m.generator = Json{{"seed", 3}};
  m.chunks = {{"chunk-000000.bin", 8, 123, 456}, {"chunk-000001.bin", 2, 789, 10}};
  const Json json = m.ToJson();
  const DatabaseManifest back =
      DatabaseManifest::FromJson(JsonView(json, "manifest.json"));
  EXPECT_EQ(back.ToJson(), json);
  Json bad = json;
  bad["samples"] = 11;
  EXPECT_THROW(DatabaseManifest::FromJson(JsonView(bad, "manifest.json")), FileError);
  bad = json;
  bad["chunks"][0]["file"] = "../../etc/passwd";
  EXPECT_THROW(DatabaseManifest::FromJson(JsonView(bad, "manifest.json")), FileError);
  // Found by synth/manifest_fuzz: these escaped as nlohmann's type_error.
  bad = json;
  bad["chunks"][1]["bytes"] = false;
  EXPECT_NE(testing::ErrorOf([&] {
              DatabaseManifest::FromJson(JsonView(bad, "manifest.json"));
            }).find("manifest.json: key 'chunks[1].bytes': expected an integer"),
            std::string::npos);
  bad = json;
  bad["chunks"][0]["crc32"] = 1LL << 32;
  EXPECT_THROW(DatabaseManifest::FromJson(JsonView(bad, "manifest.json")), FileError);
  // Found by review: one chunk listed twice.
  bad = json;
  bad["chunks"][1]["file"] = "chunk-000000.bin";
  EXPECT_NE(testing::ErrorOf([&] {
              DatabaseManifest::FromJson(JsonView(bad, "manifest.json"));
            }).find("key 'chunks[1].file': names a chunk listed before"),
            std::string::npos);
  // From the hostile run (#18 item 8): an unknown key, a label twice, a
  // label the generator never rendered, fewer views than it made.
  const auto error = [](const Json& j) {
    return testing::ErrorOf(
        [&] { DatabaseManifest::FromJson(JsonView(j, "manifest.json")); });
  };
  bad = json;
  bad["colour"] = "red";
  EXPECT_NE(error(bad).find("key 'colour': unknown key"), std::string::npos)
      << error(bad);
  bad = json;
  bad["labels"] = {"a", "a"};
  EXPECT_NE(error(bad).find("key 'labels[1]': the label 'a' is listed twice"),
            std::string::npos)
      << error(bad);
  Json made = json;
  made["generator"] = {
      {"letters", {"a", "b~spread"}}, {"views", 2}, {"pitches_deg", {0}}};
  EXPECT_NO_THROW(DatabaseManifest::FromJson(
      JsonView(made, "manifest.json")));  // b~spread is labelled b
  bad = made;
  bad["labels"] = {"a", "zz"};
  EXPECT_NE(error(bad).find("key 'labels': [a, zz] differ from the labels of the "
                            "generator's letters [a, b]"),
            std::string::npos)
      << error(bad);
  bad = made;
  bad["views"] = {{-40, 0}};
  EXPECT_NE(error(bad).find("key 'views': 1 views; the generator made 2"),
            std::string::npos)
      << error(bad);
  EXPECT_THROW(DatabaseReader("/nonexistent-db"), FileError);
  EXPECT_THROW(DatabaseReader(testing::TempDir("db")),
               FileError);  // no manifest: unfinished
}

// The manifest names each sample's values (#15 item 4), so that another
// program needs no Sleight code to read them; a layout that differs from
// this build's is refused, and a manifest from before the names is read.
TEST(Database, ManifestNamesEachSamplesValues) {
  DatabaseManifest m;
  m.labels = {"a"};
  m.views = {{0, 0}};
  const Json json = m.ToJson();
  const auto& names = SampleParams::ValueNames();
  ASSERT_EQ(json["values"].size(), size_t(SampleParams::kNumValues));
  EXPECT_EQ(json["values"][0], "view_yaw_deg");
  EXPECT_EQ(json["values"][14], "pose_tx_m");
  EXPECT_EQ(json["values"][17], "pose_yaw_deg");
  EXPECT_EQ(json["values"][SampleParams::kNumValues - 1], "motion_angle_deg");
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  // The named value is the value: the wrist's yaw and the camera distance.
  SampleParams s;
  s.pose.yaw_deg = 33;
  s.camera_distance_m = 0.61;
  const auto values = s.ToValues();
  const auto at = [&](const std::string& name) {
    return values[size_t(std::find(names.begin(), names.end(), name) - names.begin())];
  };
  EXPECT_EQ(at("pose_yaw_deg"), 33);
  EXPECT_EQ(at("camera_distance_m"), 0.61);
  Json old = json;
  old.erase("values");
  EXPECT_NO_THROW(DatabaseManifest::FromJson(JsonView(old, "manifest.json")));
  Json other = json;
  other["values"][3] = "palm";
  EXPECT_NE(testing::ErrorOf([&] {
              DatabaseManifest::FromJson(JsonView(other, "manifest.json"));
            }).find("key 'values': are not this build's 52 per-sample values"),
            std::string::npos);
}

}  // namespace
}  // namespace sleight
