// End-to-end: sleight fit on rendered and real photos, and on bad input.
#include <gtest/gtest.h>

#include <filesystem>

#include "fit/synthetic_photo.h"
#include "fit/user_profile.h"
#include "models/pose_library.h"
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

std::string RenderedPhoto(const std::string& dir) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const SyntheticPhoto photo =
      MakeSyntheticPhoto(rig, PoseLibrary::Builtin().Get("5").pose, PhotoCamera{},
                         SyntheticPhotoOptions{}, 42);
  const std::string path = dir + "/photo.png";
  WriteImage(path, photo.rgb);
  return path;
}

TEST(FitCli, WritesAProfileOverlayAndReport) {
  const std::string dir = testing::TempDir("fitcli");
  const std::string photo = RenderedPhoto(dir);
  const Outcome o = Sleight("fit " + photo + " --out " + dir + "/profile --report " +
                            dir + "/report.json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  for (const char* f : {"profile.json", "texture.png", "overlay.png", "mask.png"})
    EXPECT_TRUE(fs::exists(dir + "/profile/" + f)) << f;
  const Json report = ReadJsonFile(dir + "/report.json");
  for (const char* key : {"iou", "evaluations", "seconds", "termination"})
    EXPECT_TRUE(report.contains(key)) << key;
  EXPECT_GT(report["iou"].get<double>(), 0.95);
  const UserProfile profile = UserProfile::Read(dir + "/profile");
  EXPECT_NEAR(profile.iou, report["iou"].get<double>(), 1e-12);
  EXPECT_GT(profile.texture_coverage, 0.2);
  const Image8 overlay = ReadImage8(dir + "/profile/overlay.png");
  EXPECT_EQ(overlay.width, 320);
}

TEST(FitCli, RealOpenHandPhotos) {
  const std::string data = testing::SharedDataDir();
  if (data.empty()) {
    if (std::getenv("CI")) FAIL() << "../shared/data is missing under CI";
    GTEST_SKIP() << "../shared/data/massey is not here";
  }
  // Two people, two lightings; `sleight eval fit` does all fifty.
  const std::string dir = testing::TempDir("fitcli");
  for (const char* name :
       {"hand1_5_dif_seg_1_cropped.jpeg", "hand2_5_top_seg_2_cropped.jpeg"}) {
    const Outcome o = Sleight("fit " + data + "/massey/5/" + name + " --out " + dir +
                              "/p --report " + dir + "/r.json");
    ASSERT_EQ(o.exit_code, 0) << o.output;
    EXPECT_GT(ReadJsonFile(dir + "/r.json")["iou"].get<double>(), 0.88) << name;
  }
  // One photo of each person with a lighter fit (the flags `fit` shares):
  // the summary, then the median per person.
  const std::string index = testing::TempDir("fitcli-index");
  WriteFileAtomically(index + "/index.csv",
                      "path,class,person,lighting\n" + data +
                          "/massey/5/hand1_5_dif_seg_1_cropped.jpeg,5,hand1,dif\n" +
                          data +
                          "/massey/5/hand2_5_top_seg_2_cropped.jpeg,5,hand2,top\n");
  const Outcome o = Sleight("eval fit --data " + index +
                            " --resolutions 64,128 --restarts 1 --max-evaluations 4000 " +
                            "--report " + dir + "/e.json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("2 photos of class 5: median IoU"), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("\n  hand1: median IoU"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("\n  hand2: median IoU"), std::string::npos) << o.output;
  const Json e = ReadJsonFile(dir + "/e.json");
  EXPECT_EQ(e["photos"].get<int>(), 2);
  EXPECT_EQ(e["resolutions"], Json::array({64, 128}));
  EXPECT_EQ(e["restarts"].get<int>(), 1);
  for (const char* person : {"hand1", "hand2"})
    EXPECT_GT(e["median_iou_per_person"][person].get<double>(), 0.85) << person;
  for (const Json& r : e["results"]) {
    ASSERT_TRUE(r.contains("evaluations")) << r.dump();
    EXPECT_LE(r["evaluations"].get<int>(), 4000);
  }
}

TEST(FitCli, BadPhotosAndOptions) {
  const std::string dir = testing::TempDir("fitcli");
  const std::string out = dir + "/out";
  WriteFileAtomically(dir + "/corrupt.jpg", "\xff\xd8\xff\xe0 not really a jpeg");
  WriteFileAtomically(dir + "/empty.png", "");
  WriteImage(dir + "/wall.png", Image8(320, 240, 3, 140));
  WriteImage(dir + "/tiny.png", Image8(8, 8, 3, 200));
  Image8 beige(320, 240, 3);
  for (size_t i = 0; i < beige.pixels.size(); i += 3)
    beige.pixels[i] = 200, beige.pixels[i + 1] = 150, beige.pixels[i + 2] = 130;
  WriteImage(dir + "/beige.png",
             beige);  // fitted once with IoU 0.9997 at the largest scale
  const std::string photo = RenderedPhoto(dir);
  // The photo as a JPEG cut at 60%: libjpeg would fill the rest with grey.
  WriteImage(dir + "/whole.jpg", ReadImage8(photo));
  const std::string jpeg = ReadFileBytes(dir + "/whole.jpg");
  WriteFileAtomically(dir + "/truncated.jpg", jpeg.substr(0, jpeg.size() * 6 / 10));
  struct Case {
    std::string args;
    int exit_code;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {"fit /nonexistent.jpg --out " + out, 1, "/nonexistent.jpg"},
      {"fit " + dir + "/corrupt.jpg --out " + out, 1, "corrupt.jpg"},
      {"fit " + dir + "/empty.png --out " + out, 1, "empty.png"},
      {"fit " + dir + "/truncated.jpg --out " + out, 1, "truncated.jpg: corrupt image"},
      {"fit " + dir + "/wall.png --out " + out, 1, "no hand"},
      {"fit " + dir + "/beige.png --out " + out, 1,
       "no hand found (the skin-coloured region covers most"},
      {"fit " + dir + "/tiny.png --out " + out, 1, "too small"},
      {"fit " + photo + " --out " + out + " --start zz", 2, "'zz'"},
      {"fit " + photo + " --out " + out + " --fov 0", 2, "--fov"},
      {"fit " + photo + " --out " + out + " --max-evaluations 5", 2, "--max-evaluations"},
      {"fit " + photo + " --out " + out + " --resolutions 64,12x", 2,
       "--resolutions: '12x'"},
      {"fit " + photo + " --out " + out + " --resolutions 64,4000", 2,
       "--resolutions: 4000 is not"},
      {"fit " + photo + " --out " + out + " --resolutions 128,64", 2,
       "--resolutions: must go coarse to fine"},
      {"fit " + photo + " --out " + out + " --restarts 99", 2, "--restarts"},
      {"fit " + photo + " --out " + out + " --prior-weight -1", 2, "--prior-weight"},
      {"fit " + photo + " --out /nonexistent-dir/p", 1, "/nonexistent-dir"},
      {"fit " + photo, 2, "--out"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const Outcome o = Sleight(c.args + " 2>&1 | grep -v '^fit:'");
    // The shell pipe hides the exit code: run again for it.
    const Outcome direct = Sleight(c.args);
    EXPECT_EQ(direct.exit_code, c.exit_code) << direct.output;
    EXPECT_NE(direct.output.find(c.mentions), std::string::npos) << direct.output;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
    EXPECT_FALSE(fs::exists(out + "/profile.json"));
  }
}

TEST(FitCli, FitsTheHandAndNotTheFaceBesideIt) {
  // A person's face beside their open hand, larger than it (issue 14).
  const std::string dir = testing::TempDir("fitface");
  const SyntheticPhoto photo = MakeHandBesideAFace(LoadDefaultRig(Side::kRight), 3);
  WriteImage(dir + "/selfie.png", photo.rgb);
  const Outcome o = Sleight("fit " + dir + "/selfie.png --out " + dir + "/p");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("a face was left out"), std::string::npos) << o.output;
  const UserProfile profile = UserProfile::Read(dir + "/p");
  EXPECT_GT(profile.iou, 0.85);
  // The fitted hand is where the rendered one is, not on the face.
  EXPECT_NEAR(profile.fitted_pose.translation_m.x, photo.pose.translation_m.x, 0.02);
  EXPECT_NEAR(profile.fitted_pose.translation_m.y, photo.pose.translation_m.y, 0.02);

  // The face alone: no hand, and the error says a face was left out.
  Image8 face_only(640, 480, 3, 150);
  DrawFace(&face_only, 320, 240, 300, glm::dvec3(0.8, 0.6, 0.5));
  WriteImage(dir + "/face.png", face_only);
  const Outcome none = Sleight("fit " + dir + "/face.png --out " + dir + "/q");
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find("no hand found"), std::string::npos) << none.output;
  EXPECT_NE(none.output.find("a face was left out"), std::string::npos) << none.output;
  EXPECT_FALSE(fs::exists(dir + "/q/profile.json"));
}

TEST(FitCli, AHugePhotoIsScaledWithAWarning) {
  const std::string dir = testing::TempDir("fitcli");
  const HandRig rig = LoadDefaultRig(Side::kRight);
  SyntheticPhotoOptions big;
  big.width = 2400;
  big.height = 1800;
  const SyntheticPhoto photo = MakeSyntheticPhoto(
      rig, PoseLibrary::Builtin().Get("5").pose, PhotoCamera{}, big, 5);
  WriteImage(dir + "/big.png", photo.rgb);
  const Outcome o =
      Sleight("fit " + dir + "/big.png --out " + dir + "/p --report " + dir + "/r.json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("warning: photo scaled"), std::string::npos) << o.output;
  const Json report = ReadJsonFile(dir + "/r.json");
  EXPECT_EQ(report["warnings"].size(), 1u);
  EXPECT_GT(report["iou"].get<double>(), 0.9);
}

}  // namespace
}  // namespace sleight
