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

// animate's options, as typed.
struct AnimateArgs {
  std::string track_path, profile_dir, out, size, view, light, side_by_side;
  bool overlay = false;
  AnimateOptions options;
};

void AddAnimateOptions(CLI::App& app, AnimateArgs* a) {
  app.add_option("track", a->track_path, "The track file (sleight track)")->required();
  app.add_option("--profile", a->profile_dir,
                 "The user profile folder: shape and texture")
      ->required();
  app.add_option("--out", a->out, "A video (.mp4, .avi) or a folder for frame-NNNNNN.png")
      ->required();
  app.add_option("--size", a->size,
                 "WIDTH,HEIGHT of the rendering (default: the track's)");
  app.add_option("--view", a->view,
                 "YAW,PITCH: another viewpoint, degrees about the hand's mean position");
  app.add_option("--light", a->light,
                 "X,Y,Z: the light's direction in the camera's frame");
  app.add_option("--ambient", a->options.lighting.ambient, "Ambient light")
      ->capture_default_str();
  app.add_option("--intensity", a->options.lighting.intensity, "Directional light")
      ->capture_default_str();
  app.add_option("--side-by-side", a->side_by_side,
                 "The input video, shown to the left of the rendering");
  app.add_flag(
      "--overlay", a->overlay,
      "Draw the hand over the input video (--side-by-side's, or the track's own)");
  app.add_option("--opacity", a->options.overlay_opacity, "Overlay: the hand's opacity")
      ->capture_default_str();
}

int RunAnimate(int argc, char** argv) {
  CLI::App app(
      "Render a track as an animation of the user's hand: alone, beside the input video, "
      "or over it.",
      "sleight animate");
  AnimateArgs a;
  AddAnimateOptions(app, &a);
  const FlagOfField flags{{"width/height", "--size"},
                          {"view_yaw_deg/view_pitch_deg", "--view"},
                          {"overlay_opacity", "--opacity"},
                          {"direction_in_cam", "--light"},
                          {"path", "--out"}};
  return RunCommand(app, argc, argv, flags, [&] {
    AnimateOptions& options = a.options;
    ParseSize(a.size, &options);
    ParseView(a.view, &options);
    if (!a.light.empty())
      options.lighting.direction_in_cam = ParseVec3(a.light, "--light");
    std::string video = a.side_by_side;
    options.layout = a.overlay       ? AnimationLayout::kOverlay
                     : video.empty() ? AnimationLayout::kAlone
                                     : AnimationLayout::kSideBySide;
    options.Check();
    const Track track = ReadTrack(a.track_path);
    if (a.overlay && video.empty()) {
      if (!track.provenance.contains("video"))
        throw OptionError("--overlay: give the video with --side-by-side");
      video = track.provenance["video"].get<std::string>();
    }
    const UserProfile profile = UserProfile::Read(a.profile_dir);
    const HandRig rig = RigFor(profile);
    TrackAnimationOptions animation;
    animation.animate = options;
    animation.out = a.out;
    animation.video = video;
    const TrackAnimationSummary summary = AnimateTrack(rig, profile, track, animation);
    std::printf("animate: %s\n", summary.OneLine().c_str());
    return 0;
  });
}

// export's options, as typed: the track, the profile and the files to write.
struct ExportArgs {
  std::string track_path, profile_dir, bvh, csv, gltf, fbx, landmarks;
};

// At least one output, of a known kind, and every one writable.
void CheckExportOutputs(const ExportArgs& a) {
  if (a.bvh.empty() && a.csv.empty() && a.gltf.empty() && a.fbx.empty() &&
      a.landmarks.empty())
    throw OptionError("export: give --bvh, --gltf, --fbx, --csv and/or --landmarks");
  if (!a.gltf.empty() && fs::path(a.gltf).extension() != ".gltf" &&
      fs::path(a.gltf).extension() != ".glb")
    throw OptionError("--gltf: the file must end in .gltf or .glb");
  if (!a.fbx.empty() && fs::path(a.fbx).extension() != ".fbx")
    throw OptionError("--fbx: the file must end in .fbx");
  for (const std::string& path : {a.bvh, a.csv, a.gltf, a.fbx, a.landmarks})
    if (!path.empty()) CheckWritable(path);
}

int Export(const ExportArgs& a) {
  CheckExportOutputs(a);
  const Track track = ReadTrack(a.track_path);
  const UserProfile profile = UserProfile::Read(a.profile_dir);
  CheckTrackHand(track, profile.hand, a.track_path);
  // Every output made in memory before any is written: a failure or a
  // kill while computing leaves the old files as they were, not some new
  // and some old (#18 item 7). The glTF and FBX, which assimp writes itself, last.
  const HandRig rig = RigFor(profile);
  const std::vector<HandPose> poses = TrackPoses(track);
  const std::string csv_text = a.csv.empty() ? "" : TrackCsv(track);
  const std::string bvh_text =
      a.bvh.empty() ? "" : BvhText(MakeBvh(rig, profile.shape, poses, track.fps));
  const Json landmarks_json =
      a.landmarks.empty() ? Json() : LandmarksJson(track, rig, profile.shape);
  if (!a.csv.empty()) WriteFileAtomically(a.csv, csv_text);
  if (!a.bvh.empty()) WriteFileAtomically(a.bvh, bvh_text);
  if (!a.landmarks.empty()) WriteJsonFile(a.landmarks, landmarks_json);
  if (!a.gltf.empty())
    WithFlags({{"path", "--gltf"}},
              [&] { WriteGltf(a.gltf, rig, profile, poses, track.fps); });
  if (!a.fbx.empty())
    WithFlags({{"path", "--fbx"}},
              [&] { WriteFbx(a.fbx, rig, profile, poses, track.fps); });
  auto to = [](const std::string& path) { return path.empty() ? "" : " -> " + path; };
  std::printf("export: %zu frames%s%s%s%s%s\n", track.frames.size(), to(a.bvh).c_str(),
              to(a.gltf).c_str(), to(a.fbx).c_str(), to(a.csv).c_str(),
              to(a.landmarks).c_str());
  return 0;
}

int RunExport(int argc, char** argv) {
  CLI::App app(
      "Export a track: BVH motion, glTF or FBX with the skinned hand and an animation, "
      "CSV of the 26 parameters.",
      "sleight export");
  ExportArgs a;
  app.add_option("track", a.track_path, "The track file (sleight track)")->required();
  app.add_option("--profile", a.profile_dir,
                 "The user profile folder (the skeleton's shape)")
      ->required();
  app.add_option("--bvh", a.bvh, "Write BVH motion (centimetres, the camera's frame)");
  app.add_option("--csv", a.csv, "Write the 26 parameters per frame as CSV");
  app.add_option("--gltf", a.gltf,
                 "Write glTF 2.0 (.gltf with its .bin, or .glb): the skinned hand and "
                 "its animation");
  app.add_option(
      "--fbx", a.fbx,
      "Write FBX (ASCII 7.4): the skinned hand and its animation, for Maya and Unity");
  app.add_option(
      "--landmarks", a.landmarks,
      "Write the 21 MediaPipe keypoints per frame as JSON (pixels and metres)");
  return RunCommand(app, argc, argv, [&] { return Export(a); });
}

}  // namespace

int RunAnimateCommand(int argc, char** argv) { return RunAnimate(argc, argv); }
int RunExportCommand(int argc, char** argv) { return RunExport(argc, argv); }

}  // namespace sleight::cli
