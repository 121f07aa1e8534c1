#include "synth/generator.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "models/collision.h"
#include "models/rig_loader.h"
#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

class GeneratorTest : public ::testing::Test {
 protected:
  GeneratorTest()
      : rig_(LoadDefaultRig(Side::kRight)), profile_(SyntheticProfile(Side::kRight, 3)) {
    options_.letters = {"a", "t", "v"};
    options_.views = 3;
    options_.per_view = 2;
    options_.size = 48;
    options_.chunk_size = 5;
    options_.seed = 7;
  }
  SynthReport Generate(const std::string& dir, const SynthOptions& options) {
    return GenerateDatabase(rig_, profile_, PoseLibrary::Builtin(), options, dir);
  }
  // Every file of a database folder, name -> bytes (the state file aside).
  static std::map<std::string, std::string> Files(const std::string& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name == "manifest.json" || name.rfind("chunk-", 0) == 0)
        files[name] = ReadFileBytes(e.path().string());
    }
    return files;
  }
  HandRig rig_;
  UserProfile profile_;
  SynthOptions options_;
};

TEST_F(GeneratorTest, CountsLabelsAndViews) {
  const std::string dir = testing::TempDir("synth") + "/db";
  const SynthReport report = Generate(dir, options_);
  EXPECT_EQ(report.samples, 18);
  EXPECT_EQ(report.chunks_written, 4);
  const DatabaseReader reader(dir);
  EXPECT_EQ(reader.manifest().labels, options_.letters);
  ASSERT_EQ(reader.manifest().views.size(), 3u);
  EXPECT_EQ(reader.manifest().views[0].first, -40);
  std::map<int, int> per_label;
  std::map<std::pair<int, int>, int> per_view;
  reader.ForEach([&](long index, const Sample& s) {
    ++per_label[s.params.label];
    ++per_view[{s.params.label, s.params.view}];
    EXPECT_EQ(s.params.label, index / 6);
    EXPECT_EQ(s.params.view_yaw_deg, reader.manifest().views[s.params.view].first);
    EXPECT_EQ(s.grey.width, 48);
  });
  EXPECT_EQ(per_label, (std::map<int, int>{{0, 6}, {1, 6}, {2, 6}}));
  for (const auto& [key, n] : per_view) EXPECT_EQ(n, 2);
}

TEST_F(GeneratorTest, BackViewsAddEveryViewFromBehind) {
  SynthOptions options = options_;
  options.back_views = true;
  options.builtin_forms = false;  // each view's sample of a letter its library pose
  EXPECT_EQ(options.total_samples(), 36);
  const std::string dir = testing::TempDir("synth-back") + "/db";
  EXPECT_EQ(Generate(dir, options).samples, 36);
  const DatabaseReader reader(dir);
  const std::vector<std::pair<double, double>> expected{{-40, 0}, {0, 0},   {40, 0},
                                                        {140, 0}, {180, 0}, {-140, 0}};
  EXPECT_EQ(reader.manifest().views, expected);
  EXPECT_TRUE(reader.manifest().generator.contains("back_views"));
  // From behind, the same letter's silhouette is about its front one
  // mirrored (the camera is on the other side of the hand).
  std::map<int, Image8> front, back;
  reader.ForEach([&](long, const Sample& s) {
    if (s.params.view == 1) front.emplace(s.params.label, s.mask);
    if (s.params.view == 4) back.emplace(s.params.label, s.mask);
  });
  ASSERT_EQ(front.size(), 3u);
  for (const auto& [label, mask] : front) {
    Image8 mirrored = back.at(label);
    for (int y = 0; y < mirrored.height; ++y)
      for (int x = 0; x < mirrored.width; ++x)
        mirrored.at(x, y) = back.at(label).at(mirrored.width - 1 - x, y);
    EXPECT_GT(MaskIoU(mask, mirrored), 0.6) << options.letters[label];
    EXPECT_LT(MaskIoU(mask, mirrored), 0.999)
        << "a perturbed sample, not the same render";
  }
  // Without back views the generator's record is what it was.
  const std::string plain = testing::TempDir("synth-front") + "/db";
  SynthOptions front_only = options_;
  front_only.builtin_forms = false;
  Generate(plain, front_only);
  EXPECT_FALSE(DatabaseReader(plain).manifest().generator.contains("back_views"));
}

TEST_F(GeneratorTest, AlternatesShareTheirLettersLabel) {
  // A wider v (an alternate, "v~wide") beside the library's: one label v,
  // its samples rendered from the wider configuration.
  PoseLibrary library = PoseLibrary::Builtin();
  LibraryPose wide = library.Get("v");
  wide.name = "v~wide";
  wide.disengagement.clear();
  wide.pose.mcp_abd(Finger::kIndex) += 6;  // 18, within the limit of 20
  library.Set(wide);
  SynthOptions options = options_;
  options.letters = {"a", "v", "v~wide"};
  options.builtin_forms = false;
  options.perturbation.spread_sigma_deg = options.perturbation.joint_sigma_deg = 0;
  const std::string dir = testing::TempDir("synth-alternates") + "/db";
  GenerateDatabase(rig_, profile_, library, options, dir);
  const DatabaseReader reader(dir);
  EXPECT_EQ(reader.manifest().labels, (std::vector<std::string>{"a", "v"}));
  std::map<int, int> per_label;
  double index_spread_of_last = 0;
  reader.ForEach(
      [&](long index, const Sample& s) {
        ++per_label[s.params.label];
        if (index == 11)
          index_spread_of_last = s.params.pose.angles_deg[FingerDof(Finger::kIndex, 1)];
      },
      /*with_images=*/false);
  // v's two samples a view are shared: one of v, one of v~wide (the last).
  EXPECT_EQ(per_label, (std::map<int, int>{{0, 6}, {1, 6}}));
  EXPECT_NEAR(index_spread_of_last, wide.pose.angles_deg[FingerDof(Finger::kIndex, 1)],
              0.01);
  EXPECT_EQ(LabelOfEntry("v~wide"), "v");
  EXPECT_EQ(LabelOfEntry("t-out"), "t-out");
  EXPECT_EQ(LabelOfEntry("~odd"), "~odd");
}

TEST_F(GeneratorTest, TheBuiltinFormsShareTheirLettersSamples) {
  // a and v have built-in forms (a third signer's), the digit 5 has none:
  // the database keeps its size, a's and v's samples split between the
  // library's letter and the form, 5's all the library's.
  SynthOptions options = options_;
  options.letters = {"a", "5", "v"};
  const std::string dir = testing::TempDir("synth-builtin-forms") + "/db";
  EXPECT_EQ(Generate(dir, options).samples, 18);
  const DatabaseReader reader(dir);
  EXPECT_EQ(reader.manifest().labels, options.letters);
  const Json& generator = reader.manifest().generator;
  ASSERT_TRUE(generator.contains("form_poses"));
  EXPECT_TRUE(generator["form_poses"].contains("a~handy"));
  EXPECT_TRUE(generator["form_poses"].contains("v~handy"));
  EXPECT_EQ(generator["form_poses"].size(), 2u);
  const PoseLibrary& forms = PoseLibrary::BuiltinForms();
  std::map<std::string, int> nearer_the_form;
  reader.ForEach(
      [&](long, const Sample& s) {
        const std::string letter = options.letters[size_t(s.params.label)];
        const HandPose& own = PoseLibrary::Builtin().Get(letter).pose;
        nearer_the_form[letter] +=
            forms.Has(letter + "~handy") &&
            ConfigurationDistance2(s.params.pose, forms.Get(letter + "~handy").pose) <
                ConfigurationDistance2(s.params.pose, own);
      },
      /*with_images=*/false);
  EXPECT_EQ(nearer_the_form, (std::map<std::string, int>{{"5", 0}, {"a", 3}, {"v", 3}}));

  SynthOptions library_only = options;
  library_only.builtin_forms = false;
  const std::string plain = testing::TempDir("synth-no-forms") + "/db";
  EXPECT_EQ(Generate(plain, library_only).samples, 18);
  EXPECT_FALSE(DatabaseReader(plain).manifest().generator.contains("form_poses"));
}

TEST_F(GeneratorTest, SameSeedSameBytesOtherSeedOtherBytes) {
  const std::string root = testing::TempDir("synth");
  Generate(root + "/one", options_);
  SynthOptions threads = options_;
  threads.threads = 1;  // the thread count does not change the content
  Generate(root + "/two", threads);
  EXPECT_EQ(Files(root + "/one"), Files(root + "/two"));
  SynthOptions other = options_;
  other.seed = 8;
  Generate(root + "/three", other);
  EXPECT_NE(Files(root + "/one")["chunk-000000.bin"],
            Files(root + "/three")["chunk-000000.bin"]);
}

TEST_F(GeneratorTest, AnInterruptedRunResumesToTheSameDatabase) {
  const std::string root = testing::TempDir("synth");
  Generate(root + "/whole", options_);
  const std::string dir = root + "/cut";
  Generate(dir, options_);
  // As a kill would leave it: the last chunks and the manifest missing, one
  // chunk damaged, a temporary file lying about.
  fs::remove(dir + "/manifest.json");
  fs::remove(dir + "/chunk-000003.bin");
  fs::remove(dir + "/chunk-000002.bin");
  std::string damaged = ReadFileBytes(dir + "/chunk-000001.bin");
  damaged[damaged.size() / 2] ^= 1;
  WriteFileAtomically(dir + "/chunk-000001.bin", damaged);
  const SynthReport resumed = Generate(dir, options_);
  EXPECT_EQ(resumed.chunks_kept, 1);
  EXPECT_EQ(resumed.chunks_written, 3);
  EXPECT_EQ(Files(dir), Files(root + "/whole"));
}

TEST_F(GeneratorTest, OtherOptionsInTheSameFolderAreRefused) {
  const std::string dir = testing::TempDir("synth") + "/db";
  Generate(dir, options_);
  SynthOptions other = options_;
  other.per_view = 3;
  EXPECT_THROW(Generate(dir, other), FileError);
}

TEST_F(GeneratorTest, MergedShardsEqualASingleRun) {
  const std::string root = testing::TempDir("synth");
  Generate(root + "/single", options_);
  for (int i = 0; i < 3; ++i) {
    SynthOptions shard = options_;
    shard.shard_index = i;
    shard.shard_count = 3;
    Generate(root + "/part" + std::to_string(i), shard);
    EXPECT_FALSE(fs::exists(root + "/part" + std::to_string(i) + "/manifest.json"));
  }
  MergeShards({root + "/part0", root + "/part1", root + "/part2"}, root + "/merged");
  EXPECT_EQ(Files(root + "/merged"), Files(root + "/single"));
  EXPECT_THROW(MergeShards({root + "/part0", root + "/part2"}, root + "/incomplete"),
               FileError);
  // A shard's chunk must be a file in its folder: merging reads and writes it there.
  Json shard = ReadJsonFile(root + "/part1/shard-1-of-3.json");
  shard["chunks"][0]["file"] = "../outside.bin";
  EXPECT_NE(testing::ErrorOf([&] { ShardManifestFromJson(JsonView(shard, "s.json")); })
                .find("s.json: key 'chunks[0].file': must be a file name inside the "
                      "database folder"),
            std::string::npos);
  // A chunk under another index's name would overwrite that chunk (or the
  // manifest) in the merged folder.
  shard = ReadJsonFile(root + "/part1/shard-1-of-3.json");
  shard["chunks"][0]["file"] = "manifest.json";
  EXPECT_NE(
      testing::ErrorOf([&] {
        ShardManifestFromJson(JsonView(shard, "s.json"));
      }).find("s.json: key 'chunks[0].file': expected chunk-000001.bin for index 1"),
      std::string::npos);
  // A shard that claims 2^30 chunks is answered from what it lists, not by
  // allocating for all of them.
  shard = ReadJsonFile(root + "/part1/shard-1-of-3.json");
  shard["total_chunks"] = 1 << 30;
  fs::create_directories(root + "/huge");
  WriteJsonFile(root + "/huge/shard-1-of-3.json", shard);
  EXPECT_NE(testing::ErrorOf([&] {
              MergeShards({root + "/huge"}, root + "/merged-huge");
            }).find("chunk 0 is in none of the shards"),
            std::string::npos);
}

TEST_F(GeneratorTest, RecordedParametersReRenderTheStoredImages) {
  const std::string dir = testing::TempDir("synth") + "/db";
  Generate(dir, options_);
  Renderer renderer(rig_);
  const auto texture = std::make_shared<Image8>(profile_.texture);
  const CollisionChecker checker(rig_);
  long checked = 0;
  DatabaseReader(dir).ForEach([&](long, const Sample& s) {
    const Sample again = RenderSample(renderer, s.params, texture, 48);
    EXPECT_EQ(again.grey.pixels, s.grey.pixels);
    EXPECT_EQ(again.mask.pixels, s.mask.pixels);
    // Perturbed, but within the limits and free of deep collisions.
    EXPECT_NO_THROW(s.params.pose.Check());
    EXPECT_FALSE(checker.Collides(s.params.pose));
    ++checked;
  });
  EXPECT_EQ(checked, 18);
}

TEST_F(GeneratorTest, SegmentationInTheLoopGivesAFramesMaskNotTheExactOne) {
  // The masks come from the skin segmentation of a colour render over a
  // random background: near the exact silhouette, not equal to it, and the
  // parameters still re-render them.
  SynthOptions options = options_;
  options.segment = true;
  options.size = 96;
  const std::string dir = testing::TempDir("synth-segment") + "/db";
  GenerateDatabase(rig_, profile_, PoseLibrary::Builtin(), options, dir);
  Renderer renderer(rig_);
  const auto texture = std::make_shared<Image8>(profile_.texture);
  double iou_sum = 0;
  int differ = 0, found = 0;
  std::set<std::vector<double>> backgrounds;
  DatabaseReader(dir).ForEach([&](long, const Sample& s) {
    const Sample again = RenderSample(renderer, s.params, texture, 96, &profile_.skin);
    EXPECT_EQ(again.mask.pixels, s.mask.pixels);
    const Sample exact = RenderSample(renderer, s.params, texture, 96);
    const double iou = MaskIoU(s.mask, exact.mask);
    const bool any = std::count(s.mask.pixels.begin(), s.mask.pixels.end(), 255) > 0;
    iou_sum += any ? iou : 0;
    differ += s.mask.pixels != exact.mask.pixels;
    found += any;
    EXPECT_TRUE(!any || iou > 0.5) << iou;
    const glm::dvec3 b = SegmentedBackground(s.params, profile_.skin);
    backgrounds.insert({b.x, b.y, b.z});
  });
  EXPECT_GE(found, 15);  // of 18: a skin-coloured wall leaves no hand to see
  EXPECT_GT(iou_sum / found, 0.75);
  EXPECT_GE(differ, 15);  // the frame's artefacts, not the render's edge
  EXPECT_EQ(backgrounds.size(), 18u);
  // Another generation over the same folder without segmentation is refused.
  EXPECT_THROW(GenerateDatabase(rig_, profile_, PoseLibrary::Builtin(), options_, dir),
               FileError);
}

TEST_F(GeneratorTest, PerturbationsStayNearTheirOwnLetter) {
  const CollisionChecker checker(rig_);
  std::vector<HandPose> letters;
  for (const std::string& l : StaticLetters())
    letters.push_back(PoseLibrary::Builtin().Get(l).pose);
  int moved = 0;
  for (int i = 0; i < 24 * 5; ++i) {
    const int label = i % 24;
    const SampleParams s =
        DrawSample(100 + i, label, 0, 0, 0, letters, {}, 0.55, checker, {});
    double own = ConfigurationDistance2(s.pose, letters[label]);
    moved += own > 1;
    for (int k = 0; k < 24; ++k) {
      if (k != label && ConfigurationDistance2(letters[k], letters[label]) > 1e-6) {
        EXPECT_LT(own, ConfigurationDistance2(s.pose, letters[k]))
            << StaticLetters()[label];
      }
    }
  }
  EXPECT_GT(moved, 100);  // most are really perturbed
}

TEST_F(GeneratorTest, BadOptions) {
  SynthOptions zero = options_;
  zero.per_view = 0;
  EXPECT_THROW(Generate(testing::TempDir("synth") + "/z", zero), OptionError);
  SynthOptions unknown = options_;
  unknown.letters = {"a", "zz"};
  EXPECT_THROW(Generate(testing::TempDir("synth") + "/u", unknown), OptionError);
  SynthOptions shard = options_;
  shard.shard_index = 3;
  shard.shard_count = 3;
  EXPECT_THROW(Generate(testing::TempDir("synth") + "/s", shard), OptionError);
}

}  // namespace
}  // namespace sleight
