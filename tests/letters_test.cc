// End-to-end checks of the configuration library through the renderer and
// the sleight letters commands.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "render/contact_sheet.h"
#include "render/render_pool.h"
#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/image_io.h"
#include "util/json_file.h"

namespace sleight {
namespace {

// Letter pairs whose front silhouettes are alike, and why (README, "The
// configuration library"). Their difference lies inside the outline: the
// paper's own point for the fist letters (section 4), and for r the crossing.
const std::set<std::pair<std::string, std::string>> kAlike = {
    {"m", "n"}, {"e", "n"}, {"e", "m"}, {"n", "t"}, {"m", "t"}, {"r", "u"}, {"k", "v"},
    {"m", "s"}, {"e", "s"}, {"n", "s"}, {"s", "t"}, {"e", "t"}, {"a", "s"}};

TEST(Letters, FrontSilhouettesDifferExceptDocumentedPairs) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const PoseLibrary& library = PoseLibrary::Builtin();
  const std::vector<std::string>& letters = StaticLetters();
  std::vector<RenderRequest> requests;
  for (const std::string& letter : letters) {
    RenderRequest request;
    request.pose = library.Get(letter).pose;
    request.camera = MakeCamera(
        128, 128, ViewPlacement{.target_in_world = HandCentre(rig, {}, request.pose)});
    requests.push_back(request);
  }
  RenderPool pool(rig, 2);
  const std::vector<RenderResult> masks = pool.RenderAll(requests);
  for (size_t i = 0; i < letters.size(); ++i) {
    for (size_t k = i + 1; k < letters.size(); ++k) {
      const double iou = MaskIoU(masks[i].mask, masks[k].mask);
      const bool alike = kAlike.count({letters[i], letters[k]}) > 0;
      // Distinct pairs differ by at least 15% of their union; alike ones by 4%.
      EXPECT_LT(iou, alike ? 0.96 : 0.85) << letters[i] << " vs " << letters[k];
    }
  }
}

using testing::Outcome;
using testing::Sleight;

TEST(Letters, SheetAndCheckCommands) {
  const std::string dir = testing::TempDir("letters");
  Outcome o =
      Sleight("letters sheet --views -40,0,40 --size 64 --out " + dir + "/sheet.png");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const Image8 sheet = ReadImage8(dir + "/sheet.png");
  EXPECT_EQ(sheet.width, 6 * (64 + 4) + 4);  // two letters of three views a row
  EXPECT_EQ(sheet.height, 26 + 12 * (64 + 18 + 4));
  o = Sleight("letters check --report " + dir + "/check.json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("0 problems"), std::string::npos) << o.output;
  const Json report = ReadJsonFile(dir + "/check.json");
  EXPECT_EQ(report["letters"].size(), 24u);
  for (const Json& row : report["letters"]) {
    EXPECT_NE(row["most_alike"], row["name"]);
    EXPECT_LT(row["most_alike_iou"].get<double>(), 0.96) << row.dump();
    EXPECT_FALSE(row["deep_collision"].get<bool>()) << row.dump();
  }
}

TEST(Letters, ConvertReproducesTheIkStartingPoint) {
  const std::string data = testing::SharedDataDir();
  if (data.empty()) {
    if (std::getenv("CI")) FAIL() << "../shared/data is missing under CI";
    GTEST_SKIP() << "../shared/data/poses/handy-poses.json is not here";
  }
  const std::string dir = testing::TempDir("letters");
  const std::string handy = data + "/poses/handy-poses.json";
  Outcome o = Sleight("letters convert --handy " + handy + " --out " + dir + "/raw.json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const PoseLibrary raw = PoseLibrary::Read(dir + "/raw.json");
  for (const std::string& letter : StaticLetters())
    EXPECT_TRUE(raw.Has(letter)) << letter;
  // Deterministic: the same command writes the same bytes.
  o = Sleight("letters convert --handy " + handy + " --out " + dir + "/again.json");
  EXPECT_EQ(ReadFileBytes(dir + "/raw.json"), ReadFileBytes(dir + "/again.json"));
  // The check reports the distance of each final letter to its recording.
  o = Sleight("letters check --reference " + handy + " --report " + dir + "/vs.json");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  const Json report = ReadJsonFile(dir + "/vs.json");
  for (const Json& row : report["letters"])
    EXPECT_TRUE(row["vs_tracked"].is_object()) << row.dump();
}

TEST(Letters, BadLibraryFilesAndNames) {
  const std::string dir = testing::TempDir("letters");
  const std::string bad = dir + "/bad.json";
  WriteFileAtomically(bad, R"({"format": "sleight-pose-library", "version": 1, "poses": [
      {"name": "a", "angles_deg": {"index_mcp_flex": 500}}]})");
  Outcome o = Sleight("letters sheet --library " + bad + " --out " + dir + "/s.png");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("poses[0].angles_deg.index_mcp_flex"), std::string::npos)
      << o.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/s.png"));
  o = Sleight("letters sheet --poses a,zz --out " + dir + "/s.png");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.output.find("'zz'"), std::string::npos) << o.output;
  o = Sleight("letters dance");
  EXPECT_EQ(o.exit_code, 2);
}

}  // namespace
}  // namespace sleight
