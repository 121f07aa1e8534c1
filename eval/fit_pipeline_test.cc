#include "eval/fit_pipeline.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "anim/animate.h"
#include "fit/synthetic_photo.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "tests/support/test_support.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/json_file.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

// A rendered photo of a made-up open hand, and a two-frame video of it, as
// `sleight fit` takes them; a small evaluation budget (the fit's accuracy is
// fit/'s tests' business, the files and checks are this one's).
class FitPipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::TempDir("fit-pipeline"));
    const HandRig rig = LoadDefaultRig(Side::kRight);
    const SyntheticPhoto photo =
        MakeSyntheticPhoto(rig, PoseLibrary::Builtin().Get("5").pose, PhotoCamera{},
                           SyntheticPhotoOptions{}, testing::kTestSeed);
    WriteImage(*dir_ + "/photo.png", photo.rgb);
    FrameSink sink(*dir_ + "/video.mp4", 30, VideoUse::kTrack);
    sink.Write(photo.rgb);
    sink.Write(photo.rgb);
    sink.Finish();
  }
  static void TearDownTestSuite() { delete dir_; }

  FitPipelineOptions Options(const std::string& out) const {
    FitPipelineOptions o;
    o.photo = *dir_ + "/photo.png";
    o.out = *dir_ + "/" + out;
    o.rig = &rig_;
    o.profile.fit.max_evaluations = 600;
    o.profile.fit.restarts = 0;
    return o;
  }

  const HandRig rig_ = LoadDefaultRig(Side::kRight);
  static std::string* dir_;
};
std::string* FitPipeline::dir_ = nullptr;

TEST_F(FitPipeline, WritesTheProfileFolderAndTheReport) {
  FitPipelineOptions o = Options("profile");
  o.report = *dir_ + "/report.json";
  const FitPipelineSummary s = RunFitPipeline(o);
  for (const char* file : {"profile.json", "texture.png", "overlay.png", "mask.png"})
    EXPECT_TRUE(fs::exists(fs::path(o.out) / file)) << file;
  EXPECT_EQ(ReadJsonFile(o.report), s.ToJson());
  EXPECT_EQ(s.ToJson()["photo"], o.photo);
  EXPECT_GT(s.result.fit.summary.photo_iou, 0.5);
  ASSERT_EQ(s.Lines().size(), 2u);  // one hand given: no "hand:" line
  EXPECT_EQ(s.Lines()[0], s.result.fit.summary.OneLine());
  EXPECT_EQ(UserProfile::Read(o.out).hand, Side::kRight);
}

TEST_F(FitPipeline, AVideoFrameBecomesTheProfilesPhoto) {
  FitPipelineOptions o = Options("from-video");
  o.photo = *dir_ + "/video.mp4";
  o.frame = 1;
  const FitPipelineSummary s = RunFitPipeline(o);
  EXPECT_EQ(s.photo, o.out + "/photo.png");
  EXPECT_TRUE(fs::exists(s.photo));
  EXPECT_EQ(UserProfile::Read(o.out).photo, s.photo);
}

TEST_F(FitPipeline, BadInputFailsBeforeAnyFileIsWritten) {
  FitPipelineOptions o = Options("never");
  o.photo = *dir_ + "/video.mp4";
  o.frame = 5;
  try {
    RunFitPipeline(o);
    FAIL() << "a frame past the video's end";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "frame");
    EXPECT_NE(std::string(e.what()).find("has only 2 frames"), std::string::npos);
  }
  o = Options("never");
  o.profile.start = "no-such-letter";
  EXPECT_ANY_THROW(RunFitPipeline(o));
  o = Options("");
  o.out.clear();
  try {
    RunFitPipeline(o);
    FAIL() << "no profile folder";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "out");
  }
  EXPECT_FALSE(fs::exists(*dir_ + "/never"));
  for (const auto& entry : fs::directory_iterator(*dir_))
    EXPECT_EQ(entry.path().filename().string().find(".photo"), std::string::npos)
        << "a temporary frame left behind: " << entry.path();
}

}  // namespace
}  // namespace sleight
