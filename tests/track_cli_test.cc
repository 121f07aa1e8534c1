// End-to-end: sleight train, classify, track and eval letters through the
// binary, on rendered footage and on the real photos and videos in
// ../shared/data; every kind of bad input gets one error line.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>
#include <regex>
#include <set>
#include <tuple>

#include "anim/animate.h"
#include "fit/synthetic_photo.h"
#include "fit/user_profile.h"
#include "tests/support/test_support.h"
#include "track/model.h"
#include "track/video.h"
#include "util/atomic_file.h"
#include "util/image_io.h"
#include "util/json_file.h"
#include "util/strings.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

using testing::Outcome;
using testing::Sleight;

int ErrorLines(const std::string& output) {
  int n = 0;
  for (size_t at = 0; (at = output.find("error:", at)) != std::string::npos; ++at) ++n;
  return n;
}

void ExpectOneError(const Outcome& o, int code, const std::string& needle) {
  EXPECT_EQ(o.exit_code, code) << o.output;
  EXPECT_EQ(ErrorLines(o.output), 1) << o.output;
  EXPECT_NE(o.output.find(needle), std::string::npos) << o.output;
}

// A made-up user, a small database, a model, and a rendered word.
class TrackCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(testing::TempDir("trackcli"));
    const std::string& r = *root_;
    ASSERT_EQ(Sleight("synth profile --seed 5 --out " + r + "/prof").exit_code, 0);
    ASSERT_EQ(
        Sleight("synth --profile " + r + "/prof --out " + r + "/db --per-view 4 --seed 3")
            .exit_code,
        0);
    // One network of one epoch beside the nearest neighbour, as the default's
    // five of four would be, for CI's time (the default: below).
    const std::string nets = HaveSilhouetteNets() ? " --networks 1 --net-epochs 1" : "";
    const Outcome train =
        Sleight("train " + r + "/db" + nets + " --out " + r + "/model.bin");
    ASSERT_EQ(train.exit_code, 0) << train.output;
    const Outcome seq =
        Sleight("synth sequence --word cab --profile " + r + "/prof --out " + r +
                "/cab.mp4 --labels " + r + "/cab.txt --truth " + r +
                "/cab-truth.json --frames " + r + "/frames --seed 77");
    ASSERT_EQ(seq.exit_code, 0) << seq.output;
  }
  static void TearDownTestSuite() { delete root_; }
  static std::string Path(const std::string& name) { return *root_ + "/" + name; }
  static std::string* root_;
};
std::string* TrackCli::root_ = nullptr;

TEST_F(TrackCli, TracksARenderedWordAndPrintsFigure7) {
  const Outcome o = Sleight(
      "track " + Path("cab.mp4") + " --profile " + Path("prof") + " --model " +
      Path("model.bin") + " --out " + Path("cab.json") + " --labels " + Path("cab.txt") +
      " --truth " + Path("cab-truth.json") + " --report " + Path("r.json"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("desired  cccc"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("filtered "), std::string::npos) << o.output;
  const Json report = ReadJsonFile(Path("r.json"));
  EXPECT_GE(report["accuracy"].get<double>(), 0.95);
  EXPECT_LE(report["joint_rms_deg"].get<double>(), 10.0);
  EXPECT_NE(o.output.find("joint angles: RMS"), std::string::npos) << o.output;
  const Json track = ReadJsonFile(Path("cab.json"));
  EXPECT_EQ(track["format"], "sleight-track");
  std::ifstream labels(Path("cab.txt"));
  int lines = 0;
  for (std::string line; std::getline(labels, line);) ++lines;
  EXPECT_EQ(int(track["frames"].size()), lines);
  EXPECT_EQ(track["frames"][0]["pose"]["format"], "sleight-pose");
}

TEST_F(TrackCli, ImageSequencesAndTheLiveStream) {
  // Issue 14 item 6, on files: the frames of the word as an image sequence
  // (a folder of frame-NNNNNN.png, or its printf pattern), and --stream,
  // one JSON line a frame on standard output as soon as it is final.
  const std::string args = " --profile " + Path("prof") + " --model " + Path("model.bin");
  const Outcome folder = Sleight("track " + Path("frames") + args + " --out " +
                                 Path("seq.json") + " --labels " + Path("cab.txt"));
  ASSERT_EQ(folder.exit_code, 0) << folder.output;
  const Json batch = ReadJsonFile(Path("seq.json"));
  std::ifstream labels(Path("cab.txt"));
  int lines = 0;
  for (std::string line; std::getline(labels, line);) ++lines;
  ASSERT_EQ(int(batch["frames"].size()), lines);
  // Unrefined, regions are matched mirrored too by default (the back of the hand).
  EXPECT_EQ(batch["provenance"]["options"]["mirror"], true);
  const Outcome pattern = Sleight("track " + Path("frames/frame-%06d.png") + args +
                                  " --out " + Path("seq2.json"));
  ASSERT_EQ(pattern.exit_code, 0) << pattern.output;
  EXPECT_EQ(ReadJsonFile(Path("seq2.json"))["frames"], batch["frames"]);

  std::string out;
  // In a subshell, so that RunCommand's own 2>&1 does not undo ours.
  const int code =
      testing::RunCommand("(" + testing::SleightBinary() + " track " + Path("frames") +
                              args + " --stream 2>" + Path("stream.err") + ")",
                          &out);
  ASSERT_EQ(code, 0) << ReadFileBytes(Path("stream.err"));
  const std::vector<std::string> streamed =
      SplitString(out.substr(0, out.find_last_not_of('\n') + 1), '\n');
  ASSERT_EQ(int(streamed.size()), lines) << out.substr(0, 500);
  int same_letter = 0;
  for (size_t k = 0; k < streamed.size(); ++k) {
    const Json frame = ParseJson(streamed[k], "line " + std::to_string(k + 1));
    EXPECT_EQ(frame["index"].get<int>(), int(k));
    same_letter += frame["letter"] == batch["frames"][k]["letter"];
  }
  EXPECT_EQ(same_letter, lines) << "a letter differs from the whole video's";
  EXPECT_NE(ReadFileBytes(Path("stream.err"))
                .find("track: " + std::to_string(lines) + " frames"),
            std::string::npos);

  // Sources that are not there: one line naming each.
  ExpectOneError(Sleight("track " + Path("frames/none-%06d.png") + args + " --stream"), 1,
                 "none-%06d.png");
  ExpectOneError(Sleight("track " + Path("frames/frame-%s.png") + args + " --stream"), 1,
                 "one %d");
  ExpectOneError(Sleight("track /dev/video63" + args + " --stream"), 1,
                 "cannot open camera 63");
  ExpectOneError(Sleight("track " + Path("cab.mp4") + args), 2, "--out");
}

TEST_F(TrackCli, FitsAndTracksTheHandAndNotTheFaceBesideIt) {
  // The rendered word in a wider frame, a drawn face of the user's skin at
  // its left: a person filming themselves (issue 14).
  const std::string video = Path("cab-face.mp4");
  {
    const UserProfile profile = UserProfile::Read(Path("prof"));
    const glm::dvec3 skin(profile.skin.mean_rgb[0] / 255, profile.skin.mean_rgb[1] / 255,
                          profile.skin.mean_rgb[2] / 255);
    VideoReader reader(Path("cab.mp4"));
    FrameSink sink(video, reader.fps(), VideoUse::kTrack);
    Image8 frame;
    while (reader.Read(&frame)) {
      Image8 wide(frame.width + 320, frame.height, 3);
      for (int y = 0; y < frame.height; ++y)
        for (int x = 0; x < wide.width; ++x)
          for (int c = 0; c < 3; ++c)
            wide.at(x, y, c) = x < 320 ? frame.at(0, y, c) : frame.at(x - 320, y, c);
      DrawFace(&wide, 150, 240, 260, skin);
      sink.Write(wide);
    }
    sink.Finish();
  }
  const Outcome fit = Sleight("fit " + video + " --frame 0 --out " + Path("fit-face"));
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  EXPECT_NE(fit.output.find("a face was left out"), std::string::npos) << fit.output;
  EXPECT_GT(UserProfile::Read(Path("fit-face")).iou, 0.8);
  // The frame becomes the profile's photo once the fit has succeeded.
  EXPECT_EQ(UserProfile::Read(Path("fit-face")).photo, Path("fit-face") + "/photo.png");
  EXPECT_EQ(ReadImage8(Path("fit-face") + "/photo.png").width,
            VideoReader(video).width());
  // A frame whose fit fails (its only skin is the face) leaves no profile
  // folder and no temporary frame beside it (#18 item 7).
  {
    FrameSink sink(Path("face-only.mp4"), 30, VideoUse::kTrack);
    const UserProfile profile = UserProfile::Read(Path("prof"));
    const glm::dvec3 skin(profile.skin.mean_rgb[0] / 255, profile.skin.mean_rgb[1] / 255,
                          profile.skin.mean_rgb[2] / 255);
    Image8 frame(480, 360, 3, 60);
    DrawFace(&frame, 240, 180, 260, skin);
    for (int k = 0; k < 3; ++k) sink.Write(frame);
    sink.Finish();
  }
  const Outcome face_only =
      Sleight("fit " + Path("face-only.mp4") + " --frame 1 --out " + Path("fit-none"));
  EXPECT_EQ(face_only.exit_code, 1) << face_only.output;
  EXPECT_NE(face_only.output.find("a face was left out"), std::string::npos)
      << face_only.output;
  EXPECT_FALSE(fs::exists(Path("fit-none")));
  for (const auto& e : fs::directory_iterator(*root_))
    EXPECT_EQ(e.path().filename().string().find(".photo.tmp"), std::string::npos)
        << e.path();

  // Frames whose region is on the hand's side (the face ends near x = 290).
  const auto on_hand = [&](const std::string& flags, const std::string& name) {
    const Outcome o = Sleight("track " + video + " --profile " + Path("prof") +
                              " --model " + Path("model.bin") + " --labels " +
                              Path("cab.txt") + " --out " + Path(name) + " " + flags);
    EXPECT_EQ(o.exit_code, 0) << o.output;
    const Json track = ReadJsonFile(Path(name));
    int n = 0;
    for (const Json& f : track["frames"]) n += f["circle"][0].get<double>() > 340;
    return double(n) / track["frames"].size();
  };
  EXPECT_EQ(on_hand("", "face.json"), 1.0);
  // Without the face detector and with the largest region, the face is
  // tracked: what the test guards against.
  EXPECT_LT(on_hand("--no-faces --candidates 1", "face-blind.json"), 0.2);
  const Outcome regions = Sleight(
      "track " + video + " --profile " + Path("prof") + " --model " + Path("model.bin") +
      " --out " + Path("face2.json") + " --regions " + Path("face-regions.png"));
  EXPECT_EQ(regions.exit_code, 0) << regions.output;
}

TEST_F(TrackCli, TrainsOnADatabaseAndLabelledPhotosTogether) {
  // Three of the rendered frames as a folder of labelled photos.
  const std::string dir = Path("photos");
  fs::create_directories(dir);
  std::string index = "path,class,person\n";
  for (const auto& [frame, letter] :
       std::vector<std::pair<int, std::string>>{{3, "c"}, {4, "c"}, {5, "c"}}) {
    const std::string name = "frame-00000" + std::to_string(frame) + ".png";
    fs::copy_file(Path("frames/" + name), dir + "/" + name,
                  fs::copy_options::overwrite_existing);
    index += name + "," + letter + ",me\n";
  }
  WriteFileAtomically(dir + "/index.csv", index);
  const Outcome o = Sleight("train " + Path("db") + " --images " + dir +
                            " --networks 0 --out " + Path("both.bin"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  // Three photos of a letter: enrolment, where each photo brings 400 variants.
  EXPECT_NE(o.output.find("3 photos with a hand, and 1200 variants"), std::string::npos)
      << o.output;
  const Outcome none = Sleight("train " + Path("db") + " --images " + dir +
                               " --variants 0 --networks 0 --out " + Path("none.bin"));
  EXPECT_NE(none.output.find("3 photos with a hand, and 0 variants"), std::string::npos)
      << none.output;
  ExpectOneError(Sleight("train " + Path("db") + " --images " + dir +
                         " --variants -5 --out " + Path("x.bin")),
                 2, "--variants");
  if (HaveSilhouetteNets()) {
    // Networks on photos alone train kPhotosAloneEpochs (20) and score at
    // kPhotosAloneTemperature unless told: one batch of three photos, 20
    // times.
    const Outcome photos = Sleight("train --images " + dir +
                                   " --variants 0 --networks 1 --out " + Path("p.bin"));
    ASSERT_EQ(photos.exit_code, 0) << photos.output;
    EXPECT_NE(photos.output.find("networks: 20/20 (100%)"), std::string::npos)
        << photos.output;
    EXPECT_EQ(TrackModel::Read(Path("p.bin")).nets.options().temperature,
              SilhouetteNetOptions::kPhotosAloneTemperature);
    ASSERT_EQ(Sleight("train --images " + dir + " --variants 0 --networks 1 " +
                      "--net-epochs 1 --net-temperature 3 --out " + Path("p3.bin"))
                  .exit_code,
              0);
    EXPECT_EQ(TrackModel::Read(Path("p3.bin")).nets.options().temperature, 3);
  }
  const Outcome c =
      Sleight("classify " + Path("both.bin") + " " + Path("frames/frame-000003.png"));
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find(": c"), std::string::npos) << c.output;
}

TEST_F(TrackCli, TrainsTheDefaultNetworksWithTheNearestMethodOnly) {
  // The defaults: silhouette networks beside the nearest neighbour in a
  // build with libtorch (of one epoch here, for CI's time), on the
  // fixture's database of 1,440 samples ...
  const Outcome defaults =
      Sleight("train " + Path("db") + " --net-epochs 1 --out " + Path("default.bin"));
  ASSERT_EQ(defaults.exit_code, 0) << defaults.output;
  const TrackModel default_model = TrackModel::Read(Path("default.bin"));
  EXPECT_EQ(default_model.nets.summary().networks, DefaultNetworkCount());
  if (HaveSilhouetteNets())
    EXPECT_EQ(default_model.nets.options().temperature,
              SilhouetteNetOptions{}.temperature);
  // ... and none, with a note, on one too small for them.
  ASSERT_EQ(Sleight("synth --profile " + Path("prof") + " --out " + Path("small-db") +
                    " --letters a,b --per-view 1 --seed 3")
                .exit_code,
            0);
  const Outcome small =
      Sleight("train " + Path("small-db") + " --out " + Path("small.bin"));
  ASSERT_EQ(small.exit_code, 0) << small.output;
  EXPECT_TRUE(TrackModel::Read(Path("small.bin")).nets.empty());
  if (HaveSilhouetteNets())
    EXPECT_NE(small.output.find("no silhouette networks: " + Path("small-db") +
                                " has 30 samples, fewer than they need"),
              std::string::npos)
        << small.output;
  EXPECT_EQ(TrackModel::Read(Path("model.bin")).nets.summary().networks,
            HaveSilhouetteNets() ? 1 : 0);
  // Another method without --networks trains none, without an error ...
  const Outcome tree =
      Sleight("train " + Path("db") + " --method tree --out " + Path("tree.bin"));
  ASSERT_EQ(tree.exit_code, 0) << tree.output;
  EXPECT_TRUE(TrackModel::Read(Path("tree.bin")).nets.empty());
  // ... and with it, one error line naming it.
  ExpectOneError(Sleight("train " + Path("db") + " --method tree --networks 2 --out " +
                         Path("x.bin")),
                 2, "--networks");
  if (!HaveSilhouetteNets()) return;
  // libtorch is in a module of its own, loaded where networks are trained or
  // run (track/silhouette_net_backend.h): a command without them does not
  // load it (nor pay its start-up), one with them does ...
  const auto loads_libtorch = [](const std::string& args) {
    Outcome o;
    o.exit_code = testing::RunCommand(
        "LD_DEBUG=files " + testing::SleightBinary() + " " + args, &o.output);
    EXPECT_EQ(o.exit_code, 0) << args;
    return o.output.find("libtorch_cpu") != std::string::npos;
  };
  EXPECT_FALSE(loads_libtorch("train " + Path("small-db") + " --networks 0 --out " +
                              Path("none.bin")));
  EXPECT_TRUE(loads_libtorch("train " + Path("small-db") +
                             " --networks 1 --net-epochs 1 --out " + Path("one.bin")));
  // ... and a module that cannot be loaded is one error line naming it.
  Outcome missing;
  missing.exit_code =
      testing::RunCommand("SLEIGHT_NETS_MODULE=" + Path("nowhere/libsleight_nets.so") +
                              " " + testing::SleightBinary() + " train " +
                              Path("small-db") + " --networks 1 --out " + Path("x.bin"),
                          &missing.output);
  ExpectOneError(missing, 1, Path("nowhere/libsleight_nets.so"));
  EXPECT_FALSE(fs::exists(Path("x.bin")));
}

TEST_F(TrackCli, HandsAreCheckedAgainstEachOther) {
  // The fixture's profile, database and model are a right hand's.
  ASSERT_EQ(Sleight("synth profile --seed 5 --hand left --out " + Path("left")).exit_code,
            0);
  ExpectOneError(Sleight("train " + Path("db") + " --hand left --out " + Path("l.bin")),
                 2, "rendered for a right hand");
  EXPECT_FALSE(fs::exists(Path("l.bin")));
  ExpectOneError(Sleight("track " + Path("cab.mp4") + " --profile " + Path("left") +
                         " --model " + Path("model.bin") + " --out " + Path("l.json")),
                 2, "is a left hand");
  ExpectOneError(
      Sleight("track " + Path("cab.mp4") + " --profile " + Path("prof") + " --model " +
              Path("model.bin") + " --hand left --out " + Path("l.json")),
      2, "--hand left");
  EXPECT_FALSE(fs::exists(Path("l.json")));
}

TEST_F(TrackCli, ClassifiesStillImages) {
  // Frame 3 holds the c; frame 40 or so the a.
  const Outcome o = Sleight("classify " + Path("model.bin") + " " +
                            Path("frames/frame-000003.png") + " --json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const Json line = Json::parse(o.output.substr(o.output.find('{')));
  EXPECT_EQ(line["letter"], "c");
}

TEST_F(TrackCli, BadInputGetsOneErrorLine) {
  const std::string model = Path("model.bin"), prof = Path("prof");
  const std::string track_args =
      " --profile " + prof + " --model " + model + " --out " + Path("bad.json");
  // A missing video, a file that is no video, a truncated one.
  ExpectOneError(Sleight("track " + Path("nothing.mp4") + track_args), 1, "nothing.mp4");
  ExpectOneError(
      Sleight("track " + Path("cab.mp4") + track_args + " --mirror --no-mirror"), 2,
      "--mirror");
  WriteFileAtomically(Path("text.mp4"), "this is not a video\n");
  ExpectOneError(Sleight("track " + Path("text.mp4") + track_args), 1, "text.mp4");
  const std::string video = ReadFileBytes(Path("cab.mp4"));
  WriteFileAtomically(Path("half.mp4"), video.substr(0, video.size() / 2));
  ExpectOneError(Sleight("track " + Path("half.mp4") + track_args), 1, "half.mp4");
  // Cut in half where the header (with the frame count) comes first, as in
  // an AVI or a faststart mp4: it opens, and ends early.
  {
    VideoReader reader(Path("cab.mp4"));
    FrameSink sink(Path("cab.avi"), reader.fps());
    for (Image8 frame; reader.Read(&frame);) sink.Write(frame);
    sink.Finish();
    const std::string avi = ReadFileBytes(Path("cab.avi"));
    WriteFileAtomically(Path("half.avi"), avi.substr(0, avi.size() / 2));
  }
  ExpectOneError(Sleight("track " + Path("half.avi") + track_args), 1,
                 "half.avi: ends after");
  {
    // Streamed, what was tracked before the cut is kept: its frames come
    // out, then the one error line (issue 14, bad input).
    std::string out;
    const int code = testing::RunCommand("(" + testing::SleightBinary() + " track " +
                                             Path("half.avi") + track_args +
                                             " --stream 2>" + Path("half.err") + ")",
                                         &out);
    EXPECT_EQ(code, 1);
    EXPECT_GT(std::count(out.begin(), out.end(), '\n'), 10) << out.substr(0, 300);
    const std::string err = ReadFileBytes(Path("half.err"));
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("half.avi: ends after"), std::string::npos) << err;
  }
  // A video without a hand: a plain wall.
  {
    cv::VideoWriter writer(Path("wall.avi"), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                           30, cv::Size(320, 240));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 20; ++i)
      writer.write(cv::Mat(240, 320, CV_8UC3, cv::Scalar(180, 170, 160)));
  }
  ExpectOneError(Sleight("track " + Path("wall.avi") + track_args), 1, "no hand found");
  EXPECT_FALSE(fs::exists(Path("bad.json")));
  // A model of another version, and a damaged one.
  std::string bytes = ReadFileBytes(model);
  std::string other = bytes;
  const uint32_t version = 99;
  std::memcpy(other.data() + 8, &version, 4);
  WriteFileAtomically(Path("v99.bin"), other);
  ExpectOneError(
      Sleight("classify " + Path("v99.bin") + " " + Path("frames/frame-000003.png")), 1,
      "version 99");
  std::string damaged = bytes;
  damaged[damaged.size() / 2] ^= 0x5a;
  WriteFileAtomically(Path("damaged.bin"), damaged);
  ExpectOneError(Sleight("track " + Path("cab.mp4") + " --profile " + prof + " --model " +
                         Path("damaged.bin") + " --out " + Path("bad.json")),
                 1, "damaged.bin");
  WriteFileAtomically(Path("short.bin"), bytes.substr(0, 100));
  ExpectOneError(
      Sleight("classify " + Path("short.bin") + " " + Path("frames/frame-000003.png")), 1,
      "short.bin");
  // An image that is not one, and one without a hand.
  WriteFileAtomically(Path("notes.png"), "not an image");
  ExpectOneError(Sleight("classify " + model + " " + Path("notes.png")), 1, "notes.png");
  WriteImage(Path("wall.png"), Image8(200, 150, 3, 170));
  ExpectOneError(Sleight("classify " + model + " " + Path("wall.png")), 1,
                 "no hand found");
  // Skin and nothing else is no hand: a 1x1 and a 3x3 image, a uniform
  // skin-coloured one (they were read as "a", "s" and "h", familiar).
  for (const auto& [name, width, height, says] :
       std::vector<std::tuple<std::string, int, int, std::string>>{
           {"one.png", 1, 1, "too small"},
           {"three.png", 3, 3, "too small"},
           {"beige.png", 320, 240, "covers most of the image"}}) {
    Image8 skin(width, height, 3);
    for (size_t i = 0; i < skin.pixels.size(); i += 3)
      skin.pixels[i] = 200, skin.pixels[i + 1] = 150, skin.pixels[i + 2] = 130;
    WriteImage(Path(name), skin);
    ExpectOneError(Sleight("classify " + model + " " + Path(name)), 1, says);
  }
  // Absurd options, labels that do not fit the video, no database.
  ExpectOneError(Sleight("track " + Path("cab.mp4") + track_args + " --window 0"), 2,
                 "--window");
  ExpectOneError(
      Sleight("track " + Path("cab.mp4") + track_args + " --configuration best"), 2,
      "--configuration");
  WriteFileAtomically(Path("few.txt"), "a\nb\n");
  ExpectOneError(
      Sleight("track " + Path("cab.mp4") + track_args + " --labels " + Path("few.txt")),
      2, "--labels");
  EXPECT_FALSE(fs::exists(Path("bad.json")));
  ExpectOneError(Sleight("train " + Path("no-db") + " --out " + Path("m.bin")), 1,
                 "no-db");
  ExpectOneError(
      Sleight("train " + Path("db") + " --out " + Path("m.bin") + " --method forest"), 2,
      "--method");
  EXPECT_FALSE(fs::exists(Path("m.bin")));
}

TEST_F(TrackCli, AnimatesAndExports) {
  const std::string track = Path("anim-track.json"), prof = Path("prof");
  ASSERT_EQ(Sleight("track " + Path("cab.mp4") + " --profile " + prof + " --model " +
                    Path("model.bin") + " --out " + track)
                .exit_code,
            0);
  const int frames = int(ReadJsonFile(track)["frames"].size());
  Outcome o = Sleight("animate " + track + " --profile " + prof + " --out " +
                      Path("sbs.mp4") + " --side-by-side " + Path("cab.mp4"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  cv::VideoCapture video(Path("sbs.mp4"));
  ASSERT_TRUE(video.isOpened());
  EXPECT_EQ(int(video.get(cv::CAP_PROP_FRAME_WIDTH)), 2 * 640);
  int read = 0;
  for (cv::Mat m; video.read(m);) ++read;
  EXPECT_EQ(read, frames);
  o = Sleight("animate " + track + " --profile " + prof + " --out " + Path("view") +
              " --view 30,10 --size 320,240 --overlay");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(fs::exists(Path("view/frame-000000.png")));
  EXPECT_TRUE(fs::exists(Path("view/frame-" +
                              std::string(6 - std::to_string(frames - 1).size(), '0') +
                              std::to_string(frames - 1) + ".png")));
  o = Sleight("export " + track + " --profile " + prof + " --bvh " + Path("m.bvh") +
              " --csv " + Path("m.csv") + " --gltf " + Path("m.glb") + " --fbx " +
              Path("m.fbx"));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(ReadFileBytes(Path("m.fbx")).find("FBXHeaderExtension"), std::string::npos);
  const std::string bvh = ReadFileBytes(Path("m.bvh"));
  EXPECT_NE(bvh.find("Frames: " + std::to_string(frames)), std::string::npos);
  int joints = 0;
  for (size_t at = 0; (at = bvh.find("JOINT ", at)) != std::string::npos; ++at) ++joints;
  EXPECT_EQ(joints + 1, 25);
  EXPECT_GT(fs::file_size(Path("m.glb")), 10000u);
  ExpectOneError(
      Sleight("export " + track + " --profile " + prof + " --gltf " + Path("m.fbx")), 2,
      "--gltf");
  const std::string csv = ReadFileBytes(Path("m.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), frames + 1);
  // Outputs through a link go to its target; a device is written, never
  // replaced by a file (as root, /dev/full once became one, exit 0).
  fs::create_symlink("m.csv", Path("csv-link.csv"));
  ASSERT_EQ(
      Sleight("export " + track + " --profile " + prof + " --csv " + Path("csv-link.csv"))
          .exit_code,
      0);
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(Path("csv-link.csv"))));
  EXPECT_EQ(ReadFileBytes(Path("m.csv")), csv);
  const Outcome to_null =
      Sleight("export " + track + " --profile " + prof + " --csv /dev/null");
  EXPECT_EQ(to_null.exit_code, 0) << to_null.output;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  if (fs::exists("/dev/full")) {
    ExpectOneError(Sleight("export " + track + " --profile " + prof + " --csv /dev/full"),
                   1, "/dev/full");
    EXPECT_TRUE(fs::is_character_file("/dev/full"));
  }

  // Bad input: an empty track, one made for the other hand, an unwritable
  // output, an absurd size.
  Json empty = ReadJsonFile(track);
  empty["frames"] = Json::array();
  WriteFileAtomically(Path("empty.json"), empty.dump());
  ExpectOneError(Sleight("animate " + Path("empty.json") + " --profile " + prof +
                         " --out " + Path("e.mp4")),
                 1, "empty.json");
  Json left = ReadJsonFile(track);
  left["hand"] = "left";  // the track's typed field, whatever its provenance says
  WriteFileAtomically(Path("left.json"), left.dump());
  ExpectOneError(Sleight("animate " + Path("left.json") + " --profile " + prof +
                         " --out " + Path("l.mp4")),
                 1, "left hand");
  ExpectOneError(Sleight("export " + Path("left.json") + " --profile " + prof +
                         " --bvh " + Path("l.bvh")),
                 1, "left hand");
  ExpectOneError(Sleight("animate " + track + " --profile " + prof + " --out " +
                         Path("no/such/dir/x.mp4")),
                 1, "no/such/dir");
  ExpectOneError(Sleight("animate " + track + " --profile " + prof + " --out " +
                         Path("x.mp4") + " --size 321,240"),
                 2, "--size");
  EXPECT_FALSE(fs::exists(Path("e.mp4")));
  EXPECT_FALSE(fs::exists(Path("l.mp4")));
  EXPECT_FALSE(fs::exists(Path("x.mp4")));

  // An input video shorter than the track (it aborted once, leaving its
  // temporary), and one cut short that still claims every frame: one error
  // line, no output and no temporary left.
  const std::string dir = Path("short-videos");
  fs::create_directories(dir);
  {
    VideoReader reader(Path("cab.mp4"));
    FrameSink shorter(dir + "/short.mp4", reader.fps(), VideoUse::kTrack),
        all(dir + "/all.avi", reader.fps());
    Image8 frame;
    for (int k = 0; reader.Read(&frame); ++k) {
      if (k + 1 < frames) shorter.Write(frame);
      all.Write(frame);
    }
    shorter.Finish();
    all.Finish();
    const std::string avi = ReadFileBytes(dir + "/all.avi");
    WriteFileAtomically(dir + "/cut.avi", avi.substr(0, avi.size() * 2 / 3));
  }
  const std::string out = Path("short-out");
  fs::create_directories(out);
  for (const std::string& flags :
       {" --side-by-side " + dir + "/short.mp4 --out " + out + "/s.mp4",
        " --overlay --side-by-side " + dir + "/short.mp4 --out " + out + "/s.avi",
        " --side-by-side " + dir + "/cut.avi --out " + out + "/c.mp4",
        " --overlay --side-by-side " + dir + "/cut.avi --out " + out + "/frames"}) {
    SCOPED_TRACE(flags);
    ExpectOneError(Sleight("animate " + track + " --profile " + prof + flags), 1,
                   flags.find("short.mp4") != std::string::npos ? "short.mp4: has"
                                                                : "cut.avi: ends after");
  }
  int leftovers = 0;
  for (const auto& entry : fs::recursive_directory_iterator(out))
    leftovers += entry.is_regular_file();
  EXPECT_EQ(leftovers, 0) << "files left in " << out;
}

TEST_F(TrackCli, RealVideosAreTrackedFrameByFrame) {
  const std::string data = testing::SharedDataDir();
  if (data.empty() || !fs::exists(data + "/videos")) {
    if (std::getenv("CI")) FAIL() << "../shared/data/videos is missing under CI";
    GTEST_SKIP() << "../shared/data/videos is not here";
  }
  for (const std::string name : {"open-close-rotate", "palm-to-thumbs-up"}) {
    SCOPED_TRACE(name);
    const std::string video = data + "/videos/" + name + ".mp4";
    const std::string prof = Path("prof-" + name);
    const Outcome fit = Sleight("fit " + video + " --frame 0 --out " + prof);
    ASSERT_EQ(fit.exit_code, 0) << fit.output;
    const Outcome o = Sleight("track " + video + " --profile " + prof + " --model " +
                              Path("model.bin") + " --out " + Path(name + ".json"));
    ASSERT_EQ(o.exit_code, 0) << o.output;
    const Json track = ReadJsonFile(Path(name + ".json"));
    const int frames = int(track["frames"].size());
    EXPECT_GE(frames, name == "open-close-rotate" ? 270 : 158);
    // The hand is in view throughout both videos.
    int found = 0;
    for (const Json& f : track["frames"]) found += f["found"].get<bool>();
    EXPECT_EQ(found, frames);
  }
}

}  // namespace
}  // namespace sleight

namespace sleight {
namespace {
namespace fs = std::filesystem;
using testing::Outcome;
using testing::Sleight;

// Issue 7's acceptance on real footage: `sleight demo --video` fits the
// video's first frame (a left hand, which it must tell), and the tracked
// hand opens and closes with the real one.
TEST(DemoOnRealVideo, FollowsTheOpeningAndClosingHand) {
  const std::string data = testing::SharedDataDir();
  if (data.empty() || !fs::exists(data + "/videos")) {
    if (std::getenv("CI")) FAIL() << "../shared/data/videos is missing under CI";
    GTEST_SKIP() << "../shared/data/videos is not here";
  }
  const std::string out = testing::TempDir("demo-video");
  const Outcome o =
      Sleight("demo --video " + data + "/videos/open-close-rotate.mp4 --out " + out);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("hand: left"), std::string::npos) << o.output;
  EXPECT_TRUE(fs::exists(out + "/report.html"));
  const Json track = ReadJsonFile(out + "/track.json");
  const Json& frames = track["frames"];
  ASSERT_GE(frames.size(), 270u);
  auto count = [&](size_t from, size_t to, const std::set<std::string>& letters) {
    int n = 0;
    for (size_t k = from; k < to && k < frames.size(); ++k)
      n += letters.count(frames[k]["letter"].get<std::string>());
    return n;
  };
  const std::set<std::string> open{"5", "4", "relaxed"}, closed{"o", "c", "fist"};
  // Frames 0-80: the open hand; 104-128: it closes (a fist at about 112).
  EXPECT_GE(count(0, 80, open), 60);
  EXPECT_GE(count(104, 128, closed), 8);
  EXPECT_EQ(count(104, 128, open), 0) << "the closed hand tracked as an open one";
  int familiar = 0;
  for (const Json& f : frames) familiar += f["familiar"].get<bool>();
  EXPECT_GE(familiar, 150);

  // The track's 21 keypoints against MediaPipe's on the same frames (the
  // issue on real video, item 5). Floors a little under what was measured
  // with each frame's pose refined against its silhouette and then from its
  // neighbours' (0.771 PCK@0.2, median 0.106 hand sizes; 0.634 and 0.142
  // refined alone, 0.417 and 0.238 without refinement): a guard, not the
  // target.
  EXPECT_NE(o.output.find("refine: "), std::string::npos) << o.output;
  EXPECT_EQ(track["hand"], "left");
  ASSERT_EQ(frames[0]["landmarks_px"].size(), 21u);
  const std::string video = data + "/videos/open-close-rotate.mp4";
  const Outcome eval =
      Sleight("eval video " + video + " --reference " + data +
              "/videos/open-close-rotate.landmarks.json --track " + out +
              "/track.json --out " + out + "/eval --report " + out + "/eval.json");
  ASSERT_EQ(eval.exit_code, 0) << eval.output;
  const Json score = ReadJsonFile(out + "/eval.json");
  EXPECT_GE(score["found_fraction"].get<double>(), 0.98) << eval.output;
  EXPECT_GE(score["pck"].get<double>(), 0.72) << eval.output;
  EXPECT_LE(score["median_error"].get<double>(), 0.125) << eval.output;
  // Palm or back, decided by refinement from both sides: measured 0.978
  // (0.912 refined alone, 0.799 without the decision, which shows the palm
  // nearly always).
  EXPECT_GE(score["side_agreement"].get<double>(), 0.93) << eval.output;
  EXPECT_EQ(score["reference_backs"], 53);
  EXPECT_NE(eval.output.find("palm or back: agrees with the reference in"),
            std::string::npos)
      << eval.output;
  EXPECT_TRUE(fs::exists(out + "/eval/landmarks.png"));
  EXPECT_TRUE(fs::exists(out + "/eval/landmark-error.png"));
  // The landmarks alone, for other programs.
  const Outcome exported = Sleight("export " + out + "/track.json --profile " + out +
                                   "/profile --landmarks " + out + "/lm.json");
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  const Json lm = ReadJsonFile(out + "/lm.json");
  EXPECT_EQ(lm["format"], "sleight-landmarks");
  EXPECT_EQ(lm["hand"], "left");
  EXPECT_EQ(lm["mediapipe_handedness"], "Right");
  EXPECT_EQ(lm["landmark_names"][4], "thumb_tip");
  ASSERT_EQ(lm["frames"].size(), frames.size());
  EXPECT_EQ(lm["frames"][10]["points_px"], frames[10]["landmarks_px"]);
  // A reference for another video is refused before any work.
  const Outcome wrong =
      Sleight("eval video " + video + " --reference " + data +
              "/videos/palm-to-thumbs-up.landmarks.json --out " + out + "/wrong");
  ExpectOneError(wrong, 1, "palm-to-thumbs-up.landmarks.json");
  EXPECT_FALSE(fs::exists(out + "/wrong"));
}

// `eval video` runs the whole pipeline on the other shared video (a right
// hand that turns palm to back and ends in a thumbs-up, over clutter). Its
// defaults were chosen on open-close-rotate: this is the held-out figure.
TEST(EvalVideo, TracksTheHeldOutVideoAgainstItsReference) {
  const std::string data = testing::SharedDataDir();
  if (data.empty() || !fs::exists(data + "/videos")) {
    if (std::getenv("CI")) FAIL() << "../shared/data/videos is missing under CI";
    GTEST_SKIP() << "../shared/data/videos is not here";
  }
  const std::string out = testing::TempDir("eval-video");
  const Outcome o =
      Sleight("eval video " + data + "/videos/palm-to-thumbs-up.mp4 --reference " + data +
              "/videos/palm-to-thumbs-up.landmarks.json --out " + out + " --report " +
              out + "/r.json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("hand: right"), std::string::npos) << o.output;
  const Json score = ReadJsonFile(out + "/r.json");
  EXPECT_EQ(score["frames"], 160);
  EXPECT_GE(score["found_fraction"].get<double>(), 0.98) << o.output;
  // Measured 0.330 (0.260 refined alone, without the neighbours' poses;
  // 0.125 without refinement): far from the 0.80 target.
  EXPECT_GE(score["pck"].get<double>(), 0.28) << o.output;
  // The back in 76 frames (the open back, 20-77, and the thumbs-up's end,
  // 142-159): measured 0.588 (0.631 refined alone, 0.500 without the decision).
  EXPECT_EQ(score["reference_backs"], 76);
  EXPECT_GE(score["side_agreement"].get<double>(), 0.55) << o.output;
  ASSERT_EQ(score["frame_median_error"].size(), 160u);
  EXPECT_TRUE(fs::exists(out + "/landmarks.png"));
}

// `eval video --repeats N` draws N databases (seeds 1..N) and reports each
// and their mean: one database's figures move by a few hundredths with its
// seed. Small databases without refinement keep it quick; the figures are
// not judged here, only that the mean is the draws'.
TEST(EvalVideo, RepeatsDrawDatabasesAndReportTheirMean) {
  const std::string data = testing::SharedDataDir();
  if (data.empty() || !fs::exists(data + "/videos")) {
    if (std::getenv("CI")) FAIL() << "../shared/data/videos is missing under CI";
    GTEST_SKIP() << "../shared/data/videos is not here";
  }
  const std::string out = testing::TempDir("eval-video-repeats");
  const std::string args = "eval video " + data +
                           "/videos/palm-to-thumbs-up.mp4 --reference " + data +
                           "/videos/palm-to-thumbs-up.landmarks.json --out " + out;
  ExpectOneError(Sleight(args + " --repeats 0"), 2, "--repeats");
  ExpectOneError(Sleight(args + " --repeats 2 --track " + out + "/none.json"), 2,
                 "--repeats");
  ExpectOneError(Sleight(args + " --networks 1 --net-epochs 0"), 2, "--net-epochs");
  ExpectOneError(Sleight(args + " --forearm-cut -2"), 2, "--forearm-cut");
  ExpectOneError(Sleight(args + " --background-spread 16"), 2, "--background-spread");
  ExpectOneError(Sleight(args + " --fit-resolutions 128,64"), 2, "--fit-resolutions");
  ExpectOneError(Sleight(args + " --fit-prior-weight -1"), 2, "--fit-prior-weight");
  // With a silhouette network beside each draw's nearest neighbour (not the
  // video pipeline's default: it lost keypoints on open-close-rotate, README).
  const std::string nets = HaveSilhouetteNets() ? " --networks 1 --net-epochs 1" : "";
  // A lighter fit of frame 0 (the flags `fit` shares, as --fit-*).
  const Outcome o = Sleight(args + " --repeats 2 --per-view 1 --no-refine" + nets +
                            " --fit-max-evaluations 3000 --report " + out + "/r.json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  std::smatch fit;
  ASSERT_TRUE(
      std::regex_search(o.output, fit, std::regex("fit [^\\n]*, (\\d+) evaluations")))
      << o.output;
  EXPECT_LE(std::stoi(fit[1]), 3000) << fit[0];
  EXPECT_NE(o.output.find("over 2 databases, mean"), std::string::npos) << o.output;
  if (HaveSilhouetteNets()) {
    EXPECT_NE(o.output.find("networks: 1 silhouette network on 135 samples"),
              std::string::npos)
        << o.output;
  }
  const Json r = ReadJsonFile(out + "/r.json");
  EXPECT_EQ(r["format"], "sleight-eval-video-repeats");
  ASSERT_EQ(r["draws"].size(), 2u);
  double sum = 0;
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(r["draws"][k]["seed"], k + 1);
    EXPECT_EQ(r["draws"][k]["format"], "sleight-eval-video");
    sum += r["draws"][k]["pck"].get<double>();
    EXPECT_TRUE(fs::exists(out + "/seed-" + std::to_string(k + 1) + "/landmarks.png"));
  }
  const Json& pck = r["mean"]["pck"];
  EXPECT_NEAR(pck["mean"].get<double>(), sum / 2, 1e-9);
  EXPECT_LE(pck["low"].get<double>(), pck["mean"].get<double>());
  EXPECT_GE(pck["high"].get<double>(), pck["mean"].get<double>());
  EXPECT_EQ(r["mean"]["found_fraction"]["low"], 1.0) << o.output;
}

}  // namespace
}  // namespace sleight
