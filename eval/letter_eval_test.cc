#include "eval/letter_eval.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <vector>

#include "eval/photo_training.h"
#include "tests/support/test_support.h"
#include "track/model.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

// A folder like the Massey set's with a few of its photos: hand1's a, b
// and l, two repetitions in each lighting condition asked for (linked),
// and one photo of a letter that is not static (j, left out).
class SmallMassey : public ::testing::Test {
 protected:
  void SetUp() override {
    shared_ = testing::SharedDataDir();
    if (shared_.empty() || !fs::exists(shared_ + "/massey/index.csv")) {
      if (std::getenv("CI")) FAIL() << "../shared/data/massey is missing under CI";
      GTEST_SKIP() << "../shared/data/massey is not here";
    }
  }
  std::string Folder(const std::vector<std::string>& lights) {
    const std::string dir = testing::TempDir("small-massey");
    std::string index = "path,class,person,lighting,rep,static_letter\n";
    auto add = [&](const std::string& letter, const std::string& light, int rep) {
      const std::string name = "hand1_" + letter + "_" + light + "_seg_" +
                               std::to_string(rep) + "_cropped.jpeg";
      fs::create_directories(dir + "/" + letter);
      fs::create_symlink(shared_ + "/massey/" + letter + "/" + name,
                         dir + "/" + letter + "/" + name);
      index += letter + "/" + name + "," + letter + ",hand1," + light + "," +
               std::to_string(rep) + ",yes\n";
    };
    for (const char* letter : {"a", "b", "l"})
      for (const std::string& light : lights)
        for (int rep : {1, 2}) add(letter, light, rep);
    add("j", lights[0], 1);
    WriteFileAtomically(dir + "/index.csv", index);
    return dir;
  }
  std::string shared_;
};

TEST_F(SmallMassey, LightingProtocolInTheLibrary) {
  const std::string dir = Folder({"bot", "top"});
  LetterEvalOptions options;
  options.data = dir;
  options.protocol = LetterProtocol::kLighting;
  options.cache = dir + "/cache";
  options.bootstrap.resamples = 200;
  const LetterEvalSummary s = EvaluateLetters(options);
  EXPECT_EQ(s.photos, 12);
  EXPECT_EQ(s.no_hand, 0);
  ASSERT_EQ(s.folds.size(), 2u);
  EXPECT_EQ(s.folds[0]["fold"], "hand1 without bot");
  EXPECT_EQ(s.folds[0]["tested"], 6);
  ASSERT_EQ(s.per_person.size(), 1u);
  // Three letters, trained in the other lighting: well above chance (1/3).
  EXPECT_GE(s.overall.accuracy, 0.6) << s.Report();
  EXPECT_LE(s.overall.low, s.overall.accuracy);
  EXPECT_GE(s.overall.high, s.overall.accuracy);
  EXPECT_EQ(s.OneLine().rfind("eval letters lighting: accuracy ", 0), 0u) << s.OneLine();
  EXPECT_NE(s.Report().find("  hand1: "), std::string::npos) << s.Report();
  const Json j = s.ToJson("c.png");
  EXPECT_EQ(j["format"], "sleight-eval-letters");
  EXPECT_EQ(j["per_letter"].size(), 24u);
  EXPECT_EQ(j["confusion_image"], "c.png");
  // The masks are cached; a second run reads them and agrees.
  EXPECT_FALSE(fs::is_empty(options.cache));
  LetterEvalSummary again = EvaluateLetters(options);
  again.seconds = s.seconds;
  EXPECT_EQ(again.ToJson("c.png"), j);
}

TEST_F(SmallMassey, TrainsOnThePhotosAndClassifiesThem) {
  const std::string dir = Folder({"top"});
  ModelTrainingOptions options;
  options.images = dir;
  options.variants = 2;
  ModelTrainingSummary summary;
  const TrackModel model = TrainModel(nullptr, options, &summary);
  EXPECT_EQ(summary.photos, 6);
  EXPECT_EQ(summary.variants, 2);
  EXPECT_GT(summary.photo_variants, 6);
  EXPECT_EQ(summary.PhotosLine(), "6 photos with a hand, and " +
                                      std::to_string(summary.photo_variants) +
                                      " variants of them");
  EXPECT_EQ(model.labels.size(), 3u);
  EXPECT_EQ(model.provenance["variants"], 2);
  // A training photo is its own nearest sample.
  const ImageMatch match =
      ClassifyPhoto(model, ReadImage8(dir + "/b/hand1_b_top_seg_2_cropped.jpeg", 3));
  ASSERT_TRUE(match.found);
  EXPECT_EQ(model.labels[match.prediction.label], "b");
  // 2 photos a letter: enrolment, 400 variants by default; more than 3, none.
  EXPECT_EQ(AutoPhotoVariants(ReadPhotoIndex(dir)), 400);
  EXPECT_EQ(AutoPhotoVariants(ReadPhotoIndex(Folder({"bot", "top"}))), 0);
}

// Enrolment's variants are the protocol's unless typed: 400 for enrolled
// (as `train --images` makes for a few photos a letter), 100 for
// cross-renders.
TEST(LetterEvalOptions, PhotoVariantsAreTheProtocols) {
  LetterEvalOptions o;
  o.protocol = LetterProtocol::kEnrolled;
  EXPECT_EQ(o.PhotoAugment().variants, 400);
  o.protocol = LetterProtocol::kCrossRenders;
  EXPECT_EQ(o.PhotoAugment().variants, 100);
  o.augment.variants = 7;
  EXPECT_EQ(o.PhotoAugment().variants, 7);
  o.augment.variants = 0;
  EXPECT_EQ(o.PhotoAugment().variants, 0);
}

TEST(LetterEvalOptions, FilledHolesAreTheProtocols) {
  LetterEvalOptions o;
  o.protocol = LetterProtocol::kEnrolled;
  EXPECT_EQ(o.PhotoAugment().fill_holes, kEnrolmentFillHoles);
  o.protocol = LetterProtocol::kCrossRenders;
  EXPECT_EQ(o.PhotoAugment().fill_holes, 0);
  o.augment.fill_holes = 0.25;
  EXPECT_EQ(o.PhotoAugment().fill_holes, 0.25);
  o.augment.fill_holes = 2;
  o.data = "d";
  EXPECT_NE(testing::ErrorOf([&] { o.Check(); }).find("fill_holes"), std::string::npos);
}

TEST(LetterEvalOptions, ErrorsNameTheirFields) {
  const auto error = [](const std::function<void(LetterEvalOptions*)>& change) {
    LetterEvalOptions o;
    o.data = "d";
    change(&o);
    return testing::ErrorOf([&] { o.Check(); });
  };
  EXPECT_EQ(error([](LetterEvalOptions*) {}), "");
  EXPECT_EQ(testing::ErrorOf([] { ParseLetterProtocol("fancy"); }).rfind("protocol: ", 0),
            0u);
  EXPECT_EQ(error([](LetterEvalOptions* o) {
              o->repeats = 2;
            }).rfind("repeats: only with protocol sim2real", 0),
            0u);
  EXPECT_EQ(error([](LetterEvalOptions* o) { o->pairs = "p.png"; }).rfind("pairs: ", 0),
            0u);
  EXPECT_EQ(error([](LetterEvalOptions* o) { o->alternates = true; }),
            "alternates: only with letters_from");
  EXPECT_EQ(error([](LetterEvalOptions* o) {
              o->augment.variants = -3;
            }).rfind("augment.variants: must be", 0),
            0u);
  EXPECT_EQ(error([](LetterEvalOptions* o) {
              o->augment.gradient = 1.5;
            }).rfind("augment.gradient: ", 0),
            0u);
  EXPECT_EQ(error([](LetterEvalOptions* o) {
              o->bootstrap.resamples = 5;
            }).rfind("bootstrap.resamples: ", 0),
            0u);
  EXPECT_EQ(error([](LetterEvalOptions* o) {
              o->protocol = LetterProtocol::kSim2Real;
            }).rfind("rig: ", 0),
            0u);
  EXPECT_EQ(error([](LetterEvalOptions* o) { o->data.clear(); }).rfind("data: ", 0), 0u);
  ModelTrainingOptions train;
  EXPECT_EQ(testing::ErrorOf([&] { train.Check(); }).rfind("database: ", 0), 0u);
  train.images = "d";
  train.variants = -2;
  EXPECT_EQ(testing::ErrorOf([&] { train.Check(); }).rfind("variants: ", 0), 0u);
}

}  // namespace
}  // namespace sleight
