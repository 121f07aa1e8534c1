// The letter-recognition acceptance on real photos (../shared/data/massey,
// two people): the default configuration against the floors, the
// paper's own configuration reported beside it, and sim2real. Slow (the
// photos are segmented once, then cached): labelled "slow", left out of the
// sanitizer run.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/test_support.h"
#include "util/json_file.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

class MasseyLetters : public ::testing::Test {
 protected:
  void SetUp() override {
    data_ = testing::SharedDataDir();
    if (data_.empty() || !fs::exists(data_ + "/massey/index.csv")) {
      if (std::getenv("CI")) FAIL() << "../shared/data/massey is missing under CI";
      GTEST_SKIP() << "../shared/data/massey is not here";
    }
    if (cache_.empty()) cache_ = testing::TempDir("massey-cache");
  }
  Json Eval(const std::string& protocol, const std::string& extra = "") {
    const std::string report = testing::TempDir("massey-" + protocol) + "/r.json";
    const testing::Outcome o = testing::Sleight("eval letters --data " + data_ + "/massey --protocol " + protocol +
                                                " --cache " + cache_ + " --report " + report + " " + extra);
    EXPECT_EQ(o.exit_code, 0) << o.output;
    std::printf("%s", o.output.substr(o.output.find("eval letters")).c_str());
    EXPECT_TRUE(fs::exists(fs::path(report).replace_extension("").string() + "-confusion.png"));
    return ReadJsonFile(report);
  }
  std::string data_;
  static std::string cache_;
};
std::string MasseyLetters::cache_;

TEST_F(MasseyLetters, DefaultConfigurationMeetsTheFloors) {
  const Json lighting = Eval("lighting");
  EXPECT_GE(lighting["accuracy"].get<double>(), 0.90);
  EXPECT_EQ(lighting["no_hand"].get<int>(), 0);
  EXPECT_EQ(lighting["photos"].get<int>(), 1195);
  EXPECT_EQ(lighting["per_person"].size(), 2u);
  EXPECT_EQ(lighting["per_letter"].size(), 24u);
  const Json cross = Eval("cross-person");
  EXPECT_GE(cross["accuracy"].get<double>(), 0.80);
  const Json person = Eval("person-cv");
  EXPECT_GE(person["accuracy"].get<double>(), 0.97);
  // The paper's configuration, faithfully, is selectable and reported; it
  // is well below ours on these photos.
  const Json paper = Eval("lighting", "--paper");
  EXPECT_LT(paper["accuracy"].get<double>(), lighting["accuracy"].get<double>() - 0.1);
  EXPECT_EQ(paper["features"], "grey");
}

TEST_F(MasseyLetters, Sim2RealLearnsFromRenderedHandsAlone) {
  // Trained only on a database rendered from one open-hand photo per
  // person: far above chance (1/24), though far from real training data.
  const Json s = Eval("sim2real");
  EXPECT_GE(s["accuracy"].get<double>(), 0.35);
}

}  // namespace
}  // namespace sleight
