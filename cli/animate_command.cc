// sleight animate and sleight export: the tracked motion rendered, and in
// formats other tools open.
#include <cstdio>
#include <filesystem>

#include "anim/animate.h"
#include "anim/animate_track.h"
#include "anim/export.h"
#include "anim/gltf_export.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "fit/user_profile.h"
#include "models/rig_loader.h"
#include "track/tracker.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight::cli {
namespace fs = std::filesystem;
namespace {

void ParseSize(const std::string& text, AnimateOptions* o) {
  if (text.empty()) return;
  const std::vector<double> v = ParseNumberList(text, "--size");
  if (v.size() != 2 || v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) || v[0] < 2 ||
      v[1] < 2)
    throw OptionError("--size: expected WIDTH,HEIGHT in pixels, e.g. 640,480, got '" +
                      text + "'");
  o->width = int(v[0]);
  o->height = int(v[1]);
}

void ParseView(const std::string& text, AnimateOptions* o) {
  if (text.empty()) return;
  const std::vector<double> v = ParseNumberList(text, "--view");
  if (v.size() != 2)
    throw OptionError("--view: expected YAW,PITCH in degrees, e.g. 30,10, got '" + text +
                      "'");
  o->view_yaw_deg = v[0];
  o->view_pitch_deg = v[1];
}

HandRig RigFor(const UserProfile& profile) { return LoadDefaultRig(profile.hand); }

int RunAnimate(int argc, char** argv) {
  CLI::App app(
      "Render a track as an animation of the user's hand: alone, beside the input video, "
      "or over it.",
      "sleight animate");
  std::string track_path, profile_dir, out, size, view, light, side_by_side;
  bool overlay = false;
  AnimateOptions options;
  app.add_option("track", track_path, "The track file (sleight track)")->required();
  app.add_option("--profile", profile_dir, "The user profile folder: shape and texture")
      ->required();
  app.add_option("--out", out, "A video (.mp4, .avi) or a folder for frame-NNNNNN.png")
      ->required();
  app.add_option("--size", size, "WIDTH,HEIGHT of the rendering (default: the track's)");
  app.add_option("--view", view,
                 "YAW,PITCH: another viewpoint, degrees about the hand's mean position");
  app.add_option("--light", light, "X,Y,Z: the light's direction in the camera's frame");
  app.add_option("--ambient", options.lighting.ambient, "Ambient light")
      ->capture_default_str();
  app.add_option("--intensity", options.lighting.intensity, "Directional light")
      ->capture_default_str();
  app.add_option("--side-by-side", side_by_side,
                 "The input video, shown to the left of the rendering");
  app.add_flag(
      "--overlay", overlay,
      "Draw the hand over the input video (--side-by-side's, or the track's own)");
  app.add_option("--opacity", options.overlay_opacity, "Overlay: the hand's opacity")
      ->capture_default_str();
  const FlagOfField flags{{"width/height", "--size"},
                          {"view_yaw_deg/view_pitch_deg", "--view"},
                          {"overlay_opacity", "--opacity"},
                          {"direction_in_cam", "--light"},
                          {"path", "--out"}};
  return RunCommand(app, argc, argv, flags, [&] {
    ParseSize(size, &options);
    ParseView(view, &options);
    if (!light.empty()) options.lighting.direction_in_cam = ParseVec3(light, "--light");
    std::string video = side_by_side;
    options.layout = overlay         ? AnimationLayout::kOverlay
                     : video.empty() ? AnimationLayout::kAlone
                                     : AnimationLayout::kSideBySide;
    options.Check();
    const Track track = ReadTrack(track_path);
    if (overlay && video.empty()) {
      if (!track.provenance.contains("video"))
        throw OptionError("--overlay: give the video with --side-by-side");
      video = track.provenance["video"].get<std::string>();
    }
    const UserProfile profile = UserProfile::Read(profile_dir);
    const HandRig rig = RigFor(profile);
    TrackAnimationOptions animation;
    animation.animate = options;
    animation.out = out;
    animation.video = video;
    const TrackAnimationSummary summary = AnimateTrack(rig, profile, track, animation);
    std::printf("animate: %s\n", summary.OneLine().c_str());
    return 0;
  });
}

int RunExport(int argc, char** argv) {
  CLI::App app(
      "Export a track: BVH motion, glTF or FBX with the skinned hand and an animation, "
      "CSV of the 26 parameters.",
      "sleight export");
  std::string track_path, profile_dir, bvh, csv, gltf, fbx, landmarks;
  app.add_option("track", track_path, "The track file (sleight track)")->required();
  app.add_option("--profile", profile_dir,
                 "The user profile folder (the skeleton's shape)")
      ->required();
  app.add_option("--bvh", bvh, "Write BVH motion (centimetres, the camera's frame)");
  app.add_option("--csv", csv, "Write the 26 parameters per frame as CSV");
  app.add_option("--gltf", gltf,
                 "Write glTF 2.0 (.gltf with its .bin, or .glb): the skinned hand and "
                 "its animation");
  app.add_option(
      "--fbx", fbx,
      "Write FBX (ASCII 7.4): the skinned hand and its animation, for Maya and Unity");
  app.add_option(
      "--landmarks", landmarks,
      "Write the 21 MediaPipe keypoints per frame as JSON (pixels and metres)");
  return RunCommand(app, argc, argv, [&] {
    if (bvh.empty() && csv.empty() && gltf.empty() && fbx.empty() && landmarks.empty())
      throw OptionError("export: give --bvh, --gltf, --fbx, --csv and/or --landmarks");
    if (!gltf.empty() && fs::path(gltf).extension() != ".gltf" &&
        fs::path(gltf).extension() != ".glb")
      throw OptionError("--gltf: the file must end in .gltf or .glb");
    if (!fbx.empty() && fs::path(fbx).extension() != ".fbx")
      throw OptionError("--fbx: the file must end in .fbx");
    for (const std::string& path : {bvh, csv, gltf, fbx, landmarks})
      if (!path.empty()) CheckWritable(path);
    const Track track = ReadTrack(track_path);
    const UserProfile profile = UserProfile::Read(profile_dir);
    CheckTrackHand(track, profile.hand, track_path);
    // Every output made in memory before any is written: a failure or a
    // kill while computing leaves the old files as they were, not some new
    // and some old (#18 item 7). The glTF and FBX, which assimp writes itself, last.
    const HandRig rig = RigFor(profile);
    const std::vector<HandPose> poses = TrackPoses(track);
    const std::string csv_text = csv.empty() ? "" : TrackCsv(track);
    const std::string bvh_text =
        bvh.empty() ? "" : BvhText(MakeBvh(rig, profile.shape, poses, track.fps));
    const Json landmarks_json =
        landmarks.empty() ? Json() : LandmarksJson(track, rig, profile.shape);
    if (!csv.empty()) WriteFileAtomically(csv, csv_text);
    if (!bvh.empty()) WriteFileAtomically(bvh, bvh_text);
    if (!landmarks.empty()) WriteJsonFile(landmarks, landmarks_json);
    if (!gltf.empty())
      WithFlags({{"path", "--gltf"}},
                [&] { WriteGltf(gltf, rig, profile, poses, track.fps); });
    if (!fbx.empty())
      WithFlags({{"path", "--fbx"}},
                [&] { WriteFbx(fbx, rig, profile, poses, track.fps); });
    std::printf("export: %zu frames%s%s%s%s%s\n", track.frames.size(),
                bvh.empty() ? "" : (" -> " + bvh).c_str(),
                gltf.empty() ? "" : (" -> " + gltf).c_str(),
                fbx.empty() ? "" : (" -> " + fbx).c_str(),
                csv.empty() ? "" : (" -> " + csv).c_str(),
                landmarks.empty() ? "" : (" -> " + landmarks).c_str());
    return 0;
  });
}

}  // namespace

int RunAnimateCommand(int argc, char** argv) { return RunAnimate(argc, argv); }
int RunExportCommand(int argc, char** argv) { return RunExport(argc, argv); }

}  // namespace sleight::cli
