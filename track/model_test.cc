#include "track/model.h"

#include <gtest/gtest.h>

#include <cstring>

#include "fit/user_profile.h"
#include "models/rig_loader.h"
#include "synth/database.h"
#include "synth/generator.h"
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
      if ((x - 32.0) * (x - 32.0) / (rx * rx) + (y - 32.0) * (y - 32.0) / (ry * ry) <=
          1) {
        grey->at(x, y) = uint8_t(100 + 2 * x);
        mask->at(x, y) = 255;
      }
}

// Letters a (upright ellipses) and b (lying ones), `per_letter` samples of
// each, a little smaller each time.
TrackModel EllipseModel(const TrainOptions& options, int per_letter) {
  ModelBuilder builder(options);
  Image8 grey, mask;
  SampleRecord record;
  for (int k = 0; k < per_letter; ++k) {
    DrawEllipse(20 - k % 4, 28 - k % 5, &grey, &mask);
    record.label = builder.LabelIndex("a");
    EXPECT_TRUE(builder.Add(grey, mask, record));
    DrawEllipse(28 - k % 5, 16 - k % 4, &grey, &mask);
    record.label = builder.LabelIndex("b");
    EXPECT_TRUE(builder.Add(grey, mask, record));
  }
  return builder.Finish(Json::object());
}

TrackModel TwoSampleModel(const TrainOptions& options) {
  return EllipseModel(options, 1);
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
                .find("rings.bin: key 'features': channels: need grey, "
                      "silhouette or detail rings"),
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
  EXPECT_NE(testing::ErrorOf([&] {
              TrackModel::Read(path);
            }).find("deep.bin (header): line 1: nested deeper than 256"),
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
  EXPECT_EQ(TrackModel::Read(dir + "/one.bin").labels,
            (std::vector<std::string>{"a", "b"}));
  model.labels = {"a", "a"};
  model.Write(dir + "/twice.bin");
  EXPECT_NE(testing::ErrorOf([&] {
              TrackModel::Read(dir + "/twice.bin");
            }).find("the label 'a' is listed twice"),
            std::string::npos);
}

// The bytes a version-1 writer made of the same model (written at version
// 3, without networks): version 1 in the magic's and the header's field,
// the classifier's options text without the three HNSW values, no graph
// flag, no networks' count; the CRC again.
std::string AsVersion1(std::string bytes) {
  bytes.resize(bytes.size() - 4 - 4);  // the CRC, the networks' count (0)
  const uint32_t one = 1;
  std::memcpy(&bytes[8], &one, 4);
  const size_t version = bytes.find("\"version\":3");
  EXPECT_NE(version, std::string::npos);
  bytes[version + 10] = '1';
  uint64_t header = 0, count = 0;
  std::memcpy(&header, &bytes[12], 8);
  std::memcpy(&count, &bytes[20 + header], 8);
  const size_t at =
      20 + header + 8 + count * (12 + 8 * 37);  // the classifier's options text
  uint32_t text_size = 0;
  std::memcpy(&text_size, &bytes[at], 4);
  std::string text = bytes.substr(at + 4, text_size);
  for (int k = 0; k < 3; ++k) text.resize(text.rfind(' '));
  const uint32_t new_size = uint32_t(text.size());
  bytes = bytes.substr(0, at) + std::string(reinterpret_cast<const char*>(&new_size), 4) +
          text + bytes.substr(at + 4 + text_size);
  bytes.resize(bytes.size() - 4);  // the graph flag (0)
  const uint32_t crc = Crc32(bytes);
  return bytes + std::string(reinterpret_cast<const char*>(&crc), 4);
}

TEST(TrackModel, Version1ModelsAreStillRead) {
  TrainOptions options;
  options.classifier.project_dims = 0;
  const std::string dir = testing::TempDir("model");
  TwoSampleModel(options).Write(dir + "/v2.bin");
  const TrackModel v2 = TrackModel::Read(dir + "/v2.bin");
  const TrackModel v1 =
      TrackModel::FromBytes(AsVersion1(ReadFileBytes(dir + "/v2.bin")), "v1.bin");
  EXPECT_EQ(v1.labels, v2.labels);
  EXPECT_EQ(v1.classifier.options().method, ClassifierMethod::kNearest);
  const std::vector<float> query(v1.features.dimension(), 0.5f);
  EXPECT_EQ(v1.classifier.Predict(query).sample, v2.classifier.Predict(query).sample);
  // A version this build does not know names the versions it reads.
  std::string v9 = ReadFileBytes(dir + "/v2.bin");
  v9[8] = 9;
  EXPECT_NE(testing::ErrorOf([&] {
              TrackModel::FromBytes(v9, "v9.bin");
            }).find("v9.bin: a model of version 9"),
            std::string::npos);
}

TEST(TrackModel, DatabaseTrainingStreamsProjectedFeatures) {
  // Issue #17: a database larger than the PCA's sample is read twice, the
  // sample's raw features for the PCA first, then every feature projected
  // as it is read; the model is the one training on raw features gives.
  const HandRig rig = LoadDefaultRig(Side::kRight);
  SynthOptions synth;
  synth.letters = {"a", "b", "5"};
  synth.views = 3;
  synth.per_view = 8;  // 72 samples
  synth.size = 64;
  synth.chunk_size = 16;
  synth.seed = testing::kTestSeed;
  const std::string dir = testing::TempDir("model-stream");
  GenerateDatabase(rig, SyntheticProfile(Side::kRight, 1), PoseLibrary::Builtin(), synth,
                   dir + "/db");
  TrainOptions options;
  options.classifier.project_dims = 8;
  options.classifier.fit_samples = 50;
  options.stream_above = 0;
  ModelBuilder streamed(options);
  AddDatabase(rig, dir + "/db", &streamed);
  ASSERT_TRUE(streamed.projected());
  ASSERT_EQ(streamed.size(), 72);
  EXPECT_EQ(streamed.features()[0].size(), 8u);
  options.stream_above = 72;  // not more than that: held raw
  ModelBuilder raw(options);
  AddDatabase(rig, dir + "/db", &raw);
  EXPECT_FALSE(raw.projected());
  EXPECT_EQ(raw.features()[0].size(), size_t(options.features.dimension()));
  const TrackModel a = streamed.Finish(Json::object()), b = raw.Finish(Json::object());
  EXPECT_EQ(a.classifier.projected_dimension(), 8);
  EXPECT_EQ(a.classifier.dimension(), b.classifier.dimension());
  int same = 0;
  for (long i = 0; i < 72; ++i)
    same += a.classifier.PredictSample(i).sample == b.classifier.PredictSample(i).sample;
  EXPECT_GE(same, 70);
  EXPECT_NEAR(a.familiar_distance, b.familiar_distance, 1e-3 * b.familiar_distance);
  // With the HNSW index the model writes and reads back with its graph.
  options.stream_above = 0;
  options.classifier.method = ClassifierMethod::kHnsw;
  ModelBuilder hnsw(options);
  AddDatabase(rig, dir + "/db", &hnsw);
  hnsw.Finish(Json::object()).Write(dir + "/hnsw.bin");
  const TrackModel back = TrackModel::Read(dir + "/hnsw.bin");
  EXPECT_EQ(back.classifier.options().method, ClassifierMethod::kHnsw);
  EXPECT_EQ(back.classifier.PredictSample(3).sample,
            a.classifier.PredictSample(3).sample);
}

TEST(TrackModel, SilhouetteNetworksTrainWithTheModelAndReadBack) {
  TrainOptions options;
  options.classifier.project_dims = 0;
  options.nets.networks = 2;
  options.nets.epochs = 1;
  options.nets.width = 4;
  options.nets.threads = 1;
  if (!HaveSilhouetteNets()) {
    EXPECT_THROW(ModelBuilder{options}, OptionError);
    GTEST_SKIP() << "built without libtorch";
  }
  const TrackModel model = EllipseModel(options, 16);
  ASSERT_FALSE(model.nets.empty());
  EXPECT_EQ(model.nets.classes(), 2);
  EXPECT_EQ(model.nets.summary().networks, 2);
  const std::string path = testing::TempDir("model") + "/nets.bin";
  model.Write(path);
  const TrackModel back = TrackModel::Read(path);
  ASSERT_FALSE(back.nets.empty());
  Image8 grey, mask;
  DrawEllipse(18, 25, &grey, &mask);
  const std::vector<uint8_t> silhouette = CanonicalSilhouette(mask);
  EXPECT_EQ(back.nets.LogProbabilities({silhouette}),
            model.nets.LogProbabilities({silhouette}));
  // The combined answer is a sample of the answered letter, and at a
  // temperature this low the nearest neighbour's.
  const std::vector<float> feature = InvariantFeature(grey, mask, model.features);
  TrackModel cold = back;
  cold.nets.set_temperature(1e-3);
  const Prediction p = cold.Predict(feature, silhouette);
  EXPECT_EQ(p.label, cold.classifier.Predict(feature).label);
  EXPECT_EQ(cold.samples[size_t(p.sample)].label, p.label);
  EXPECT_NEAR(p.distance, cold.classifier.Predict(feature).distance, 1e-4);
}

TEST(TrackModel, SilhouetteNetworksNeedTheExactNearestNeighbour) {
  TrainOptions options;
  options.nets.networks = 1;
  options.classifier.method = ClassifierMethod::kTree;
  EXPECT_THROW(options.Check(), OptionError);
}

TEST(TrackModel, DefaultNetworksTrainOnDatabasesOfTheirSize) {
  TrainOptions options;
  const int n = DefaultNetworkCount();
  EXPECT_EQ(DefaultNetworkCount(options, 0), n);  // no database: photos
  EXPECT_EQ(DefaultNetworkCount(options, kMinDefaultNetworkSamples), n);
  EXPECT_EQ(DefaultNetworkCount(options, options.stream_above), n);
  EXPECT_EQ(DefaultNetworkCount(options, kMinDefaultNetworkSamples - 1), 0);
  EXPECT_EQ(DefaultNetworkCount(options, options.stream_above + 1), 0);
  EXPECT_NE(NoDefaultNetworksReason(options, 120).find("120 samples, fewer than"),
            std::string::npos);
  EXPECT_NE(NoDefaultNetworksReason(options, options.stream_above + 1).find("more than"),
            std::string::npos);
  EXPECT_EQ(NoDefaultNetworksReason(options, 7200), "");
  options.classifier.method = ClassifierMethod::kTree;
  EXPECT_EQ(DefaultNetworkCount(options, 7200), 0);
}

}  // namespace
}  // namespace sleight
