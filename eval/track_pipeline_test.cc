#include "eval/track_pipeline.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "anim/animate.h"
#include "models/rig_loader.h"
#include "synth/generator.h"
#include "synth/sequence.h"
#include "tests/support/test_support.h"
#include "track/track.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/json_file.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

// A made-up user's profile, a small model of two letters, and a rendered
// word of them with its labels and truth, as `sleight track` takes them.
class TrackPipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::TempDir("track-pipeline"));
    const fs::path dir(*dir_);
    const HandRig rig = LoadDefaultRig(Side::kRight);
    const UserProfile profile = SyntheticProfile(Side::kRight, testing::kTestSeed % 1000);
    profile.Write((dir / "profile").string());
    SynthOptions synth;
    synth.letters = {"a", "b"};
    synth.views = 5;
    synth.per_view = 3;
    synth.seed = testing::kTestSeed;
    GenerateDatabase(rig, profile, PoseLibrary::Builtin(), synth, (dir / "db").string());
    TrainFromDatabase(rig, (dir / "db").string(), TrainOptions{})
        .Write((dir / "model.bin").string());
    SequenceOptions s;
    s.word = "ab";
    s.width = 320;
    s.height = 240;
    s.seed = testing::kTestSeed + 1;
    const CollisionChecker checker(rig, profile.shape);
    const std::vector<SequenceFrame> frames =
        PlanSequence(PoseLibrary::Builtin(), checker, s);
    FrameSink sink((dir / "input.mp4").string(), s.fps, VideoUse::kTrack);
    RenderSequence(rig, profile, frames, s,
                   [&](int, const Image8& rgb) { sink.Write(rgb); });
    sink.Finish();
    WriteFileAtomically((dir / "labels.txt").string(), SequenceLabelsText(frames));
    WriteSequenceTruth((dir / "truth.json").string(),
                       MakeSequenceTruth(s, profile, frames));
    frames_ = long(frames.size());
  }
  static void TearDownTestSuite() { delete dir_; }

  static TrackPipelineOptions Options() {
    TrackPipelineOptions o;
    o.video = *dir_ + "/input.mp4";
    o.profile = *dir_ + "/profile";
    o.model = *dir_ + "/model.bin";
    o.progress_label = "";
    return o;
  }
  static std::string* dir_;
  static long frames_;
};
std::string* TrackPipeline::dir_ = nullptr;
long TrackPipeline::frames_ = 0;

TEST_F(TrackPipeline, WritesTheTrackReportAndSheetAndLogsTheSummary) {
  TrackPipelineOptions o = Options();
  o.out = *dir_ + "/out/track.json";
  o.labels = *dir_ + "/labels.txt";
  o.truth = *dir_ + "/truth.json";
  o.report = *dir_ + "/out/report.json";
  o.regions = *dir_ + "/out/regions.png";
  fs::create_directories(*dir_ + "/out");
  std::string logged;
  o.log = [&](const std::string& line) { logged += line + "\n"; };
  const TrackPipelineSummary s = RunTrackPipeline(o);
  EXPECT_EQ(s.frames, frames_);
  EXPECT_GT(s.frames_with_hand, frames_ / 2);
  ASSERT_TRUE(s.labels.has_value());
  ASSERT_TRUE(s.poses.has_value());
  EXPECT_EQ(s.truth_frames, frames_);
  EXPECT_GT(s.labels->accuracy(), 0.5);
  EXPECT_EQ(s.regions, o.regions);
  // The lines logged are the summary's, in its order.
  EXPECT_EQ(logged, s.ToString());
  EXPECT_EQ(s.Lines().front(), s.OneLine());
  EXPECT_NE(s.OneLine().find("; wrote " + o.out), std::string::npos);
  EXPECT_NE(s.Figure7().find("desired  "), std::string::npos);
  EXPECT_EQ(s.JointLine().rfind("joint angles: RMS ", 0), 0u);

  const Track track = ReadTrack(o.out);
  EXPECT_EQ(long(track.frames.size()), frames_);
  EXPECT_EQ(track.provenance["model"], o.model);
  EXPECT_EQ(track.provenance["options"]["stream"], false);
  const Json report = ReadJsonFile(o.report);
  EXPECT_EQ(report, s.ToJson());
  EXPECT_EQ(report["format"], "sleight-track-report");
  EXPECT_TRUE(fs::exists(o.regions));
}

TEST_F(TrackPipeline, StreamsEveryFrameAsTheWholeVideoDoes) {
  TrackPipelineOptions o = Options();
  o.stream = true;
  long emitted = 0;
  o.on_frame = [&](const TrackFrame& frame) { EXPECT_EQ(frame.index, emitted++); };
  const TrackPipelineSummary s = RunTrackPipeline(o);
  EXPECT_EQ(emitted, frames_);
  EXPECT_EQ(s.frames, frames_);
  EXPECT_TRUE(s.out.empty());
  EXPECT_EQ(s.OneLine().find("wrote"), std::string::npos);
}

TEST_F(TrackPipeline, ChecksNameTheirFieldsBeforeAnyFrame) {
  TrackPipelineOptions o = Options();
  o.log = [](const std::string& line) { ADD_FAILURE() << "logged " << line; };
  try {
    RunTrackPipeline(o);
    ADD_FAILURE() << "no error without out or stream";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "out");
    EXPECT_EQ(std::string(e.what()), "out: the track file is required (or stream)");
  }
  o.out = *dir_ + "/never.json";
  const std::string labels = *dir_ + "/short-labels.txt";
  WriteFileAtomically(labels, "a\nb\n");
  o.labels = labels;
  try {
    RunTrackPipeline(o);
    ADD_FAILURE() << "no error for labels far from the video's length";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "labels");
  }
  o.labels.clear();
  o.check_inputs = [](const UserProfile&, const TrackModel&) {
    throw OptionError("hand", "refused");
  };
  EXPECT_EQ(testing::ErrorOf([&] { RunTrackPipeline(o); }), "hand: refused");
  EXPECT_FALSE(fs::exists(o.out));
}

}  // namespace
}  // namespace sleight
