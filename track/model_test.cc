#include "track/model.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight {
namespace {

// A grey ellipse of half-axes (rx, ry) on a black 64x64 frame, and its mask.
void DrawEllipse(int rx, int ry, Image8* grey, Image8* mask) {
  *grey = Image8(64, 64, 1);
  *mask = Image8(64, 64, 1);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      if ((x - 32.0) * (x - 32.0) / (rx * rx) + (y - 32.0) * (y - 32.0) / (ry * ry) <= 1) {
        grey->at(x, y) = uint8_t(100 + 2 * x);
        mask->at(x, y) = 255;
      }
}

TrackModel TwoSampleModel(const TrainOptions& options) {
  ModelBuilder builder(options);
  Image8 grey, mask;
  SampleRecord record;
  DrawEllipse(20, 28, &grey, &mask);
  record.label = builder.LabelIndex("a");
  EXPECT_TRUE(builder.Add(grey, mask, record));
  DrawEllipse(28, 16, &grey, &mask);
  record.label = builder.LabelIndex("b");
  EXPECT_TRUE(builder.Add(grey, mask, record));
  return builder.Finish(Json::object());
}

TEST(TrackModel, EveryFeatureOptionReadsBack) {
  // grid_size, grid_weight and detail_scale were not written: a model
  // trained with --grid-size 6 could not be read ("the classifier does not
  // match"), one with --detail-scale was read with the default.
  TrainOptions options;
  options.classifier.project_dims = 0;
  options.features.grid_size = 6;
  options.features.grid_weight = 2.5;
  options.features.detail_scale = 0.2;
  const std::string path = testing::TempDir("model") + "/m.bin";
  TwoSampleModel(options).Write(path);
  const TrackModel back = TrackModel::Read(path);
  EXPECT_EQ(back.features.grid_size, 6);
  EXPECT_EQ(back.features.grid_weight, 2.5);
  EXPECT_EQ(back.features.detail_scale, 0.2);
  EXPECT_EQ(back.features.dimension(), options.features.dimension());
}

TEST(TrackModel, FeatureOptionsThatFailTheirCheckAreACorruptModel) {
  TrainOptions options;
  options.classifier.project_dims = 0;
  TrackModel model = TwoSampleModel(options);
  // Orientation alone has no rings: the tracker could not compute it.
  model.features.channels = kChannelOrientation;
  FeatureMatrix features(2, model.features.dimension());
  features.setRandom();
  model.classifier = Classifier::Train(features, {0, 1}, options.classifier);
  const std::string path = testing::TempDir("model") + "/rings.bin";
  model.Write(path);
  EXPECT_NE(testing::ErrorOf([&] { TrackModel::Read(path); })
                .find("rings.bin: key 'features': features: channels need grey, silhouette or detail rings"),
            std::string::npos);
}

TEST(TrackModel, HeaderNestedTooDeepIsRefused) {
  // The header is JSON: like every JSON file it is refused past 256 levels,
  // before a copy of the provenance could overflow the stack.
  TrainOptions options;
  options.classifier.project_dims = 0;
  Json deep = Json::array();
  for (int i = 0; i < 300; ++i) deep = Json::array({deep});
  TrackModel model = TwoSampleModel(options);
  model.provenance = Json{{"notes", deep}};
  const std::string path = testing::TempDir("model") + "/deep.bin";
  model.Write(path);
  EXPECT_NE(testing::ErrorOf([&] { TrackModel::Read(path); }).find("deep.bin (header): line 1: nested deeper than 256"),
            std::string::npos);
}

TEST(TrackModel, HeaderLabelsAreUniqueAndTheSameBytesComeBack) {
  // From the hostile run (#18 items 8 and 10): a model whose labels name one
  // letter twice is refused; the file stores no run time, so the same
  // samples give the same bytes.
  TrainOptions options;
  options.classifier.project_dims = 0;
  TrackModel model = TwoSampleModel(options);
  const std::string dir = testing::TempDir("model");
  model.Write(dir + "/one.bin");
  TwoSampleModel(options).Write(dir + "/two.bin");
  EXPECT_EQ(ReadFileBytes(dir + "/one.bin"), ReadFileBytes(dir + "/two.bin"));
  EXPECT_EQ(TrackModel::Read(dir + "/one.bin").labels, (std::vector<std::string>{"a", "b"}));
  model.labels = {"a", "a"};
  model.Write(dir + "/twice.bin");
  EXPECT_NE(testing::ErrorOf([&] { TrackModel::Read(dir + "/twice.bin"); }).find("the label 'a' is listed twice"),
            std::string::npos);
}

}  // namespace
}  // namespace sleight
