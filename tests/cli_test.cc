// End-to-end: the sleight binary as a user runs it, good input and bad.
#include <gtest/gtest.h>

#include <filesystem>

#include "models/rig_loader.h"
#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/image_io.h"
#include "util/json_file.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

using testing::Outcome;
using testing::Sleight;

size_t Lines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// A failure is one line on stderr, naming what is wrong, with a non-zero
// exit and no file left in the output folder.
void ExpectCleanFailure(const std::string& args, int exit_code,
                        const std::string& mentions, const std::string& out_dir) {
  SCOPED_TRACE(args);
  const Outcome o = Sleight(args);
  EXPECT_EQ(o.exit_code, exit_code) << o.output;
  EXPECT_EQ(Lines(o.output), 1u) << o.output;
  EXPECT_NE(o.output.find(mentions), std::string::npos) << o.output;
  if (!out_dir.empty()) {
    EXPECT_TRUE(fs::is_empty(out_dir)) << "left files behind";
  }
}

std::string Write(const std::string& dir, const std::string& name,
                  const std::string& text) {
  const std::string path = dir + "/" + name;
  WriteFileAtomically(path, text);
  return path;
}

TEST(Cli, RenderWritesEveryRequestedOutput) {
  const std::string dir = testing::TempDir("cli");
  const std::string pose = Write(dir, "pose.json",
                                 R"({"format": "sleight-pose", "version": 1,
                                     "angles_deg": {"index_mcp_flex": 45}})");
  const Outcome o =
      Sleight("render --pose " + pose + " --size 96 --yaw 20 --out " + dir +
              "/c.png --grey " + dir + "/g.png --mask " + dir + "/m.png --depth " + dir +
              "/d.exr --labels " + dir + "/l.png");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const Image8 color = ReadImage8(dir + "/c.png");
  EXPECT_EQ(color.width, 96);
  EXPECT_EQ(color.channels, 3);
  const Image8 mask = ReadImage8(dir + "/m.png");
  long area = 0;
  for (uint8_t m : mask.pixels) area += m == 255;
  EXPECT_GT(area, 500);
  EXPECT_TRUE(fs::exists(dir + "/d.exr"));
  const Image8 labels = ReadImage8(dir + "/l.png");
  for (size_t i = 0; i < labels.pixels.size(); ++i) {
    ASSERT_LE(labels.pixels[i], 16);
    ASSERT_EQ(labels.pixels[i] > 0, mask.pixels[i] > 0);
  }
}

TEST(Cli, RenderWithAnotherRigAndMapping) {
  const std::string dir = testing::TempDir("cli");
  const std::string mapping = Write(dir, "map.json",
                                    R"({"format": "sleight-rig-mapping", "version": 1,
                                        "side": "left", "joints": {}})");
  const Outcome o =
      Sleight("render --rig " + DefaultRigPath(Side::kLeft) + " --rig-mapping " +
              mapping + " --size 64 --mask " + dir + "/m.png");
  EXPECT_EQ(o.exit_code, 0) << o.output;
}

TEST(Cli, BadInputGetsOneClearLine) {
  const std::string scratch = testing::TempDir("cli");
  const std::string out = testing::TempDir("cli-out");
  const std::string png = out + "/hand.png";
  const std::string malformed =
      Write(scratch, "bad.json", "{\n \"format\": \"sleight-pose\",\n ]");
  const std::string out_of_range = Write(scratch, "range.json",
                                         R"({"format": "sleight-pose", "version": 1,
                                             "angles_deg": {"ring_pip_flex": 400}})");
  const std::string corrupt_rig = Write(scratch, "rig.glb", "glTF not really");
  const std::string bad_mapping = Write(scratch, "map.json",
                                        R"({"format": "sleight-rig-mapping", "version": 1,
                                            "joints": {"elbow": "Elbow"}})");
  ExpectCleanFailure("render --pose /nonexistent/p.json --out " + png, 1,
                     "/nonexistent/p.json", out);
  ExpectCleanFailure("render --pose " + malformed + " --out " + png, 1, "line 3", out);
  ExpectCleanFailure("render --pose " + out_of_range + " --out " + png, 1,
                     "angles_deg.ring_pip_flex", out);
  ExpectCleanFailure("render --pose wave --out " + png, 2, "basic pose", out);
  ExpectCleanFailure("render --size 0 --out " + png, 2, "--size", out);
  ExpectCleanFailure("render --size 100000 --out " + png, 2, "--size", out);
  ExpectCleanFailure("render --size abc --out " + png, 2, "--size", out);
  ExpectCleanFailure("render --yaw 10 --out /nonexistent-dir/hand.png", 1,
                     "/nonexistent-dir", "");
  ExpectCleanFailure("render --out " + png + " --depth " + out + "/d.png", 1,
                     "float format", out);
  ExpectCleanFailure("render --rig /nonexistent/rig.glb --out " + png, 1,
                     "/nonexistent/rig.glb", out);
  ExpectCleanFailure("render --mask " + out + "/m.png --labels " + out + "/l.xyz", 1,
                     "l.xyz", out);
  ExpectCleanFailure("render --yaw nan --out " + png, 2, "--yaw", out);
  ExpectCleanFailure("render --roll 1e308 --out " + png, 2, "--roll", out);
  ExpectCleanFailure("render --intrinsics 480,480,1e300,0 --out " + png, 2,
                     "--intrinsics", out);
  ExpectCleanFailure("render --rig " + corrupt_rig + " --out " + png, 1, corrupt_rig,
                     out);
  ExpectCleanFailure("render --rig " + DefaultRigPath(Side::kRight) + " --rig-mapping " +
                         bad_mapping + " --out " + png,
                     1, "joints.elbow", out);
  ExpectCleanFailure("render --hand middle --out " + png, 2, "--hand", out);
  ExpectCleanFailure("render --texture " + malformed + " --out " + png, 1, malformed,
                     out);
  // A PNG libpng refuses: its own "libpng error" line used to come first
  // (#18 item 9). A flipped byte in the pixel data; a 0x0 header.
  WriteImage(scratch + "/good.png", Image8(32, 32, 3, 128));
  std::string bytes = ReadFileBytes(scratch + "/good.png");
  std::string flipped = bytes;
  flipped[flipped.find("IDAT") + 8] ^= 0x5a;
  const std::string bad_png = Write(scratch, "flipped.png", flipped);
  ExpectCleanFailure("render --texture " + bad_png + " --out " + png, 1, bad_png + ": ",
                     out);
  std::string zero = bytes;
  zero.replace(16, 8, std::string(8, '\0'));  // IHDR width and height
  const std::string zero_png = Write(scratch, "zero.png", zero);
  ExpectCleanFailure("render --texture " + zero_png + " --out " + png, 1, zero_png + ": ",
                     out);
  ExpectCleanFailure("render --skin 2,0,0 --out " + png, 2, "--skin", out);
  ExpectCleanFailure("render", 2, "--out", "");
  ExpectCleanFailure("render --frobnicate 3 --out " + png, 2, "frobnicate", out);
  ExpectCleanFailure("sheet --views 10,x --out " + png, 2, "--views", out);
  ExpectCleanFailure("sheet --poses rest,,fist --out " + png, 2, "--poses", out);
  ExpectCleanFailure("bench teapot", 2, "teapot", "");
  ExpectCleanFailure("paint", 2, "unknown command", "");
  // Seeds are whole numbers in range (CLI11 alone made -1 and 2^64 into
  // 2^64 - 1); a negative frame is not "no frame".
  ExpectCleanFailure("synth profile --seed -1 --out " + out + "/p", 2, "--seed", out);
  ExpectCleanFailure("synth profile --seed 18446744073709551616 --out " + out + "/p", 2,
                     "--seed", out);
  ExpectCleanFailure("bench render --seed 1e3", 2, "--seed", "");
  ExpectCleanFailure("fit " + png + " --frame -1 --out " + out + "/p", 2, "--frame", out);
  ExpectCleanFailure("version --bogus", 2, "--bogus", "");
  // Memory an option asks for is bounded, with the figure (#18 item 5): 400
  // tiles of 1024 px used 4 GB.
  std::string many = "rest";
  for (int i = 1; i < 100; ++i) many += ",rest";
  ExpectCleanFailure(
      "sheet --poses " + many + " --views -40,-20,20,40 --size 1024 --out " + png, 2,
      "--poses x --views at --size: 400 tiles of 1024x1024 need about 2.5 GB; at most "
      "2.1 GB",
      out);
}

// The libraries name an options field ("tile_size: ..."); each command says
// it as the flag the user typed, whatever the field is called.
TEST(Cli, ErrorsNameTheFlagOfTheField) {
  const std::string out = testing::TempDir("cli-flags");
  const auto error = [](const std::string& args) {
    const Outcome o = Sleight(args);
    EXPECT_EQ(o.exit_code, 2) << args << ": " << o.output;
    return o.output;
  };
  EXPECT_NE(error("sheet --size 8 --out " + out + "/s.png")
                .find("sheet: error: --size: tile size must be 16..2048"),
            std::string::npos);
  EXPECT_NE(error("sheet --pitch 95 --out " + out + "/s.png")
                .find("error: --pitch: must be within [-89, 89]"),
            std::string::npos);
  EXPECT_NE(error("train db --project -1 --out " + out + "/m.bin")
                .find("error: --project: must be 0..4096"),
            std::string::npos);
  EXPECT_NE(error("train db --method svm --out " + out + "/m.bin")
                .find("error: --method: expected tree, nearest or hnsw, got 'svm'"),
            std::string::npos);
  EXPECT_NE(error("synth --profile p --yaw-range 200 --out " + out + "/db")
                .find("error: --yaw-range: must be 0..180"),
            std::string::npos);
  const std::string track =
      "track v.mp4 --profile p --model m.bin --out " + out + "/t.json";
  EXPECT_NE(error(track + " --familiar-scale 0")
                .find("error: --familiar-scale: must be in (0, 100]"),
            std::string::npos);
  // The old spelling still works and is the one named.
  EXPECT_NE(error(track + " --familiar-factor 0")
                .find("error: --familiar-factor: must be in (0, 100]"),
            std::string::npos);
  EXPECT_NE(error(track + " --configuration fancy")
                .find("error: --configuration: expected letter or sample"),
            std::string::npos);
  EXPECT_NE(error("eval letters --data d --protocol fancy")
                .find("error: --protocol: expected person-cv"),
            std::string::npos);
  // Nested options (the generator's perturbations, refinement, the
  // segmentation and the bootstrap) name the flag too, not outer.field.
  EXPECT_NE(error("synth --profile p --group-sigma 99 --out " + out + "/db")
                .find("error: --group-sigma: must be in [0, 30]"),
            std::string::npos);
  EXPECT_NE(error(track + " --side-window 0")
                .find("error: --side-window: must be between 1 and 301 frames"),
            std::string::npos);
  EXPECT_NE(error("eval letters --data d --grabcut-side 5")
                .find("error: --grabcut-side: 0 (the whole photo at full size)"),
            std::string::npos);
  EXPECT_NE(error("eval letters --data d --bootstrap 5")
                .find("error: --bootstrap: expected 100..1000000"),
            std::string::npos);
  EXPECT_NE(error("train db --features bogus --out " + out + "/m.bin")
                .find("error: --features: unknown channel 'bogus'"),
            std::string::npos);
  EXPECT_TRUE(fs::is_empty(out));
}

TEST(Cli, SheetAndDemoWritePictures) {
  const std::string dir = testing::TempDir("cli");
  Outcome o =
      Sleight("sheet --poses rest,fist --views -30,30 --size 48 --out " + dir + "/s.png");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(ReadImage8(dir + "/s.png").width,
            4 * 52 + 4);  // two poses of two views a row
  o = Sleight("demo --out " + dir + "/demo");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  for (const char* f : {"sheet-right.png",
                        "sheet-left.png",
                        "letters.png",
                        "photo.png",
                        "profile/profile.json",
                        "profile/overlay.png",
                        "db/manifest.json",
                        "db-sheet.png",
                        "relaxed.png",
                        "relaxed-mask.png",
                        "relaxed-depth.exr",
                        "relaxed-labels.png",
                        "model.bin",
                        "input.mp4",
                        "input-labels.txt",
                        "input-truth.json",
                        "track.json",
                        "side-by-side.mp4",
                        "side-by-side.png",
                        "joint-error.png",
                        "report.html"})
    EXPECT_TRUE(fs::exists(dir + "/demo/" + f)) << f;
  // The report's figures are sleight track's for the same inputs.
  const std::string report = ReadFileBytes(dir + "/demo/report.html");
  EXPECT_NE(report.find("letter accuracy"), std::string::npos);
  EXPECT_NE(report.find("desired  "), std::string::npos);
  const std::string d = dir + "/demo/";
  const Outcome t =
      Sleight("track " + d + "input.mp4 --profile " + d + "profile --model " + d +
              "model.bin --out " + dir + "/t.json --labels " + d +
              "input-labels.txt --truth " + d + "input-truth.json");
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const size_t at = t.output.find("accuracy ");
  ASSERT_NE(at, std::string::npos);
  const std::string key = "letter accuracy</th><td>";
  const size_t in_report = report.find(key);
  ASSERT_NE(in_report, std::string::npos);
  EXPECT_NEAR(std::stod(report.substr(in_report + key.size(), 8)),
              std::stod(t.output.substr(at + 9, 8)), 5e-4);
  // Bad input for the user's own material: one error line, nothing done.
  o = Sleight("demo --out " + dir + "/demo2 --photo " + dir + "/nothing.jpg");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("nothing.jpg"), std::string::npos) << o.output;
  o = Sleight("demo --out " + dir + "/demo2 --word jazz");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  o = Sleight("demo --out " + dir + "/demo2 --fit-resolutions 64,x");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--fit-resolutions: 'x'"), std::string::npos) << o.output;
}

TEST(Cli, BenchSynthMeasuresBothPaths) {
  // The plain renders and segmentation in the loop, in one run.
  const Outcome o = Sleight("bench synth --samples 360 --size 64 --json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const Json j = Json::parse(o.output.substr(o.output.find('{')));
  EXPECT_EQ(j["samples"].get<long>(), 360);
  EXPECT_GT(j["samples_per_s"].get<double>(), 0);
  EXPECT_GT(j["segmented_samples_per_s"].get<double>(), 0);
}

TEST(Cli, BenchTrainAndIndexReportTheirFigures) {
  // Issue #17: training's time and peak memory; the searches on the same
  // projected features, exact first. Small here: the figures are the
  // README's, measured at 36,000 and 360,000 samples.
  Outcome o = Sleight("bench train --samples 360 --method hnsw --json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  Json j = Json::parse(o.output.substr(o.output.find('{')));
  EXPECT_EQ(j["samples"].get<long>(), 360);
  EXPECT_GT(j["train_s"].get<double>(), 0);
  EXPECT_GT(j["peak_rss_bytes"].get<double>(), 10e6);
  EXPECT_GT(j["model_bytes"].get<double>(), 360 * 128 * 4);
  o = Sleight(
      "bench index --sizes 360 --test-samples 360 --methods exact,hnsw "
      "--search-candidates 8,32 --json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  j = Json::parse(o.output.substr(o.output.find('{')));
  ASSERT_EQ(j["rows"].size(), 3u);
  EXPECT_EQ(j["rows"][0]["same_as_exact"].get<double>(), 1.0);
  for (const Json& row : j["rows"]) {
    EXPECT_EQ(row["database"].get<long>(), 360);
    EXPECT_GT(row["accuracy"].get<double>(), 0.5);
    EXPECT_GT(row["queries_per_s"].get<double>(), 0);
    EXPECT_GT(row["memory_bytes"].get<double>(), 360 * 128 * 4);
  }
  ExpectCleanFailure("bench index --methods hnsw", 2, "--methods", "");
  ExpectCleanFailure("bench train --samples 5", 2, "--samples", "");
}

TEST(Cli, BenchRenderPrintsJsonRecords) {
  const Outcome o = Sleight("bench render --seconds 0.05 --json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  // The records, whatever else (a sanitizer's report) shares the output.
  const size_t begin = o.output.find('['), end = o.output.rfind(']');
  ASSERT_NE(begin, std::string::npos) << o.output;
  const Json records = Json::parse(o.output.substr(begin, end - begin + 1));
  ASSERT_TRUE(records.is_array());
  EXPECT_GE(records.size(), 6u);
  int cpu_silhouettes = 0, opengl_silhouettes = 0;
  for (const Json& r : records) {
    EXPECT_TRUE(r.contains("size") && r.contains("output") && r.contains("path") &&
                r.contains("threads"));
    EXPECT_GT(r["renders_per_s"].get<double>(), 0);
    if (r["output"] == "silhouette")
      (r["path"] == "cpu" ? cpu_silhouettes : opengl_silhouettes)++;
  }
  // Both silhouette paths, in the same run.
  EXPECT_GT(cpu_silhouettes, 0);
  EXPECT_EQ(cpu_silhouettes, opengl_silhouettes);
}

TEST(Cli, HelpAndVersion) {
  EXPECT_EQ(Sleight("--help").exit_code, 0);
  EXPECT_EQ(Sleight("render --help").exit_code, 0);
  const Outcome v = Sleight("version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("sleight "), std::string::npos);
}

}  // namespace
}  // namespace sleight
