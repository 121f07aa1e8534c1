#include "synth/dataset_export.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "models/basic_poses.h"
#include "models/hand_shape.h"
#include "models/rig_loader.h"
#include "render/renderer.h"
#include "synth/generator.h"
#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

// One small database for every test: 3 letters x 3 views x 2, 64 px, in
// chunks of 7 (three parts, the last short).
class DatasetExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    rig_ = new HandRig(LoadDefaultRig(Side::kRight));
    profile_ = new UserProfile(SyntheticProfile(Side::kRight, 3));
    db_ = new std::string(testing::TempDir("export-db") + "/db");
    SynthOptions o;
    o.letters = {"a", "b", "y"};
    o.views = 3;
    o.per_view = 2;
    o.size = 64;
    o.chunk_size = 7;
    GenerateDatabase(*rig_, *profile_, PoseLibrary::Builtin(), o, *db_);
  }
  static void TearDownTestSuite() {
    delete rig_;
    delete profile_;
    delete db_;
  }
  static DatasetExportOptions AllImages(DatasetFormat format) {
    DatasetExportOptions o;
    o.format = format;
    o.rgb = o.depth = o.labels = true;
    o.batch = 4;  // batches that do not divide a part
    return o;
  }
  static DatasetExportSummary Export(const DatasetExportOptions& o,
                                     const std::string& out,
                                     const DatasetProgress& progress = nullptr) {
    return ExportDataset(*rig_, *db_, &profile_->texture, o, out, progress);
  }
  static HandRig* rig_;
  static UserProfile* profile_;
  static std::string* db_;
};
HandRig* DatasetExportTest::rig_ = nullptr;
UserProfile* DatasetExportTest::profile_ = nullptr;
std::string* DatasetExportTest::db_ = nullptr;

std::vector<uint16_t> ReadPng16(const std::string& path) {
  auto in = OIIO_NAMESPACE::ImageInput::open(path);
  EXPECT_TRUE(in) << path;
  std::vector<uint16_t> pixels(size_t(in->spec().width) * size_t(in->spec().height));
  EXPECT_TRUE(
      in->read_image(0, 0, 0, 1, OIIO_NAMESPACE::TypeDesc::UINT16, pixels.data()));
  return pixels;
}

// The folder layout: every sample's JSON and images; the keypoints project
// through the camera matrix onto their pixels, the visible ones lie on the
// mask and on the depth image's surface; the colour image is the grey one's
// colour (the same view, light and degradations).
TEST_F(DatasetExportTest, FolderHoldsEverySampleWithItsKeypointsCameraAndImages) {
  const std::string out = testing::TempDir("export-folder") + "/ds";
  const DatasetExportSummary summary = Export(AllImages(DatasetFormat::kFolder), out);
  EXPECT_EQ(summary.samples, 18);
  EXPECT_EQ(summary.parts, 3);
  EXPECT_FALSE(fs::exists(out + ".partial"));
  const Json dataset = ReadJsonFile(out + "/dataset.json");
  EXPECT_EQ(dataset["samples"], 18);
  EXPECT_EQ(dataset["keypoint_names"][8], "index_tip");
  EXPECT_EQ(dataset["values"].size(), size_t(SampleParams::kNumValues));
  EXPECT_EQ(dataset["images"], Json({"grey", "mask", "rgb", "depth", "labels"}));
  const DatabaseReader reader(*db_);
  int visible = 0, hidden = 0;
  reader.ForEach([&](long index, const Sample& sample) {
    const std::string stem = out + "/part-" +
                             std::string(index < 7    ? "000000"
                                         : index < 14 ? "000001"
                                                      : "000002") +
                             "/" + std::string(9 - std::to_string(index).size(), '0') +
                             std::to_string(index);
    const Json record = ReadJsonFile(stem + ".json");
    EXPECT_EQ(record["letter"], reader.manifest().labels[size_t(sample.params.label)]);
    EXPECT_EQ(record["params"]["pose_yaw_deg"], sample.params.pose.yaw_deg);
    const Image8 mask = ReadImage8(stem + ".mask.png");
    EXPECT_EQ(mask.pixels, sample.mask.pixels);
    EXPECT_EQ(ReadImage8(stem + ".grey.png").pixels, sample.grey.pixels);
    const std::vector<uint16_t> depth = ReadPng16(stem + ".depth.png");
    const Json& k = record["camera"]["K"];
    for (int i = 0; i < kNumLandmarks; ++i) {
      const Json& x = record["keypoints"]["camera_m"][size_t(i)];
      const Json& uv = record["keypoints"]["image_px"][size_t(i)];
      const double z = x[2];
      ASSERT_GT(z, 0.3);
      EXPECT_NEAR(double(k[0][0]) * double(x[0]) / z + double(k[0][2]), double(uv[0]),
                  0.01);
      EXPECT_NEAR(double(k[1][1]) * double(x[1]) / z + double(k[1][2]), double(uv[1]),
                  0.01);
      const int v = record["keypoints"]["visibility"][size_t(i)];
      if (v == 2) {
        ++visible;
        const int px = int(double(uv[0])), py = int(double(uv[1]));
        bool near_mask = false,
             near_surface = false;  // within 2 pixels: tips sit on the mesh's end
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            const int xx = std::clamp(px + dx, 0, 63), yy = std::clamp(py + dy, 0, 63);
            near_mask = near_mask || mask.at(xx, yy) > 0;
            const uint16_t d = depth[size_t(yy) * 64 + size_t(xx)];
            near_surface =
                near_surface || (d > 0 && std::abs(d * kDepthUnitM - z) < 0.03);
          }
        EXPECT_TRUE(near_mask) << stem << " " << LandmarkName(i);
        EXPECT_TRUE(near_surface) << stem << " " << LandmarkName(i);
      } else {
        ++hidden;
      }
    }
    const Image8 rgb = ReadImage8(stem + ".rgb.png");
    ASSERT_EQ(rgb.channels, 3);
    double difference = 0;
    for (size_t p = 0; p < sample.grey.pixels.size(); ++p) {
      const double luma = 0.299 * rgb.pixels[3 * p] + 0.587 * rgb.pixels[3 * p + 1] +
                          0.114 * rgb.pixels[3 * p + 2];
      difference += std::abs(luma - sample.grey.pixels[p]);
    }
    EXPECT_LT(difference / double(sample.grey.pixels.size()), 12) << stem;
    const Image8 labels = ReadImage8(stem + ".labels.png");
    for (size_t p = 0; p < labels.pixels.size(); ++p)
      if (sample.mask.pixels[p] == 0) EXPECT_EQ(labels.pixels[p], 0);
  });
  EXPECT_GT(visible, hidden);  // letters hide some joints, not most
  EXPECT_GT(hidden, 0);        // the fist letters hide some
}

// An open palm facing the camera shows all 21 points; a fist seen from
// behind hides its fingertips in the palm.
TEST_F(DatasetExportTest, VisibilityFollowsTheHandsOwnOcclusion) {
  Renderer renderer(*rig_);
  const auto flags = [&](const char* pose, double yaw) {
    RenderRequest request;
    request.pose = BasicPose(pose);
    ViewPlacement view;
    view.yaw_deg = yaw;
    request.camera = MakeCamera(128, 128, view);
    request.outputs = kOutputDepth;
    const RenderResult r = renderer.Render(request);
    return KeypointVisibility(
        ComputeLandmarks(*rig_, request.shape, request.pose, request.camera), r.depth,
        request.shape);
  };
  for (int v : flags("open", 0)) EXPECT_EQ(v, 2);
  const auto fist = flags("fist", 180);
  for (int tip : {4, 8, 12, 16, 20}) EXPECT_EQ(fist[size_t(tip)], 1) << LandmarkName(tip);
  for (int knuckle : {0, 5, 9, 13, 17})
    EXPECT_EQ(fist[size_t(knuckle)], 2) << LandmarkName(knuckle);
  // From the palm side the curled fingers hide the knuckles.
  const auto palm_side = flags("fist", 0);
  for (int knuckle : {5, 9, 13, 17})
    EXPECT_EQ(palm_side[size_t(knuckle)], 1) << LandmarkName(knuckle);
}

// WebDataset shards hold the folder layout's files, keyed by sample; COCO's
// annotations list every sample once, with 21 keypoints and a mask RLE.
TEST_F(DatasetExportTest, WebDatasetAndCocoLayouts) {
  const std::string dir = testing::TempDir("export-wds");
  DatasetExportOptions o;
  o.format = DatasetFormat::kWebDataset;
  Export(o, dir + "/wds");
  std::string listing;
  ASSERT_EQ(testing::RunCommand("tar -tf " + dir + "/wds/part-000001.tar", &listing), 0)
      << listing;
  EXPECT_NE(listing.find("000000007.json\n000000007.grey.png\n000000007.mask.png\n"),
            std::string::npos)
      << listing;
  EXPECT_EQ(std::count(listing.begin(), listing.end(), '\n'), 7 * 3);
  o.format = DatasetFormat::kCoco;
  Export(o, dir + "/coco");
  const Json coco = ReadJsonFile(dir + "/coco/annotations.json");
  ASSERT_EQ(coco["images"].size(), 18u);
  ASSERT_EQ(coco["annotations"].size(), 18u);
  EXPECT_EQ(coco["categories"][0]["keypoints"].size(), 21u);
  std::set<long> ids;
  for (const Json& a : coco["annotations"]) {
    ids.insert(a["id"].get<long>());
    EXPECT_EQ(a["keypoints"].size(), 63u);
    long on = 0, total = 0;
    const Json& counts = a["segmentation"]["counts"];
    for (size_t i = 0; i < counts.size(); ++i)
      (i % 2 ? on : total) += counts[i].get<long>();
    EXPECT_EQ(on, a["area"].get<long>());
    EXPECT_EQ(on + total, 64 * 64);
  }
  EXPECT_EQ(ids.size(), 18u);
  EXPECT_TRUE(
      fs::exists(dir + "/coco/" + coco["images"][3]["file_name"].get<std::string>()));
}

// An export stopped after its first part resumes from it and ends with the
// bytes of an export that ran through.
TEST_F(DatasetExportTest, ResumesFromCompleteParts) {
  const std::string dir = testing::TempDir("export-resume");
  DatasetExportOptions o;
  o.format = DatasetFormat::kWebDataset;
  Export(o, dir + "/whole");
  EXPECT_THROW(Export(o, dir + "/resumed",
                      [](long done, long) {
                        if (done == 7) throw std::runtime_error("interrupted");
                      }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir + "/resumed"));
  EXPECT_TRUE(fs::exists(dir + "/resumed.partial/part-000000.tar"));
  DatasetExportOptions other = o;
  other.depth = true;
  EXPECT_NE(testing::ErrorOf([&] {
              Export(other, dir + "/resumed");
            }).find("holds an export of another database or with other options"),
            std::string::npos);
  const DatasetExportSummary summary = Export(o, dir + "/resumed");
  EXPECT_EQ(summary.parts_kept, 1);
  for (const char* part : {"part-000000.tar", "part-000001.tar", "part-000002.tar"})
    EXPECT_EQ(ReadFileBytes(dir + "/resumed/" + part),
              ReadFileBytes(dir + "/whole/" + part))
        << part;
  EXPECT_FALSE(fs::exists(dir + "/resumed/.export-state.json"));
}

TEST_F(DatasetExportTest, RefusesBeforeAnyWork) {
  const std::string dir = testing::TempDir("export-refuse");
  DatasetExportOptions o;
  fs::create_directory(dir + "/exists");
  EXPECT_NE(testing::ErrorOf([&] {
              Export(o, dir + "/exists");
            }).find(dir + "/exists: exists; the export writes a new folder"),
            std::string::npos);
  o.rgb = true;
  EXPECT_NE(testing::ErrorOf([&] {
              ExportDataset(*rig_, *db_, nullptr, o, dir + "/a");
            }).find("rgb needs profile"),
            std::string::npos);
  const UserProfile other = SyntheticProfile(Side::kRight, 4);
  EXPECT_NE(testing::ErrorOf([&] {
              ExportDataset(*rig_, *db_, &other.texture, o, dir + "/a");
            }).find("profile: its texture is not the one"),
            std::string::npos);
  o.rgb = false;
  const HandRig left = LoadDefaultRig(Side::kLeft);
  EXPECT_NE(testing::ErrorOf([&] {
              ExportDataset(left, *db_, nullptr, o, dir + "/a");
            }).find("rendered with a right hand"),
            std::string::npos);
  EXPECT_THROW(ParseDatasetFormat("tfrecord"), OptionError);
  EXPECT_FALSE(fs::exists(dir + "/a"));
  EXPECT_FALSE(fs::exists(dir + "/a.partial"));
}

TEST(MaskRle, CountsColumnMajorRunsFromZeros) {
  Image8 mask(3, 2, 1);
  mask.at(0, 0) = 255;  // column 0: 1, 0; column 1: 0, 0; column 2: 1, 1
  mask.at(2, 0) = mask.at(2, 1) = 255;
  const Json rle = MaskRleJson(mask);
  EXPECT_EQ(rle["size"], Json({2, 3}));
  EXPECT_EQ(rle["counts"], Json({0, 1, 3, 2}));
}

}  // namespace
}  // namespace sleight
