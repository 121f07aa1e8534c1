// sleight render: one pose, any of colour / grey / mask / depth / labels.
#include <cmath>
#include <filesystem>

#include "cli/commands.h"
#include "cli/common.h"
#include "fit/user_profile.h"
#include "models/basic_poses.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/strings.h"

namespace sleight::cli {

namespace {

// render's options, as typed.
struct RenderArgs {
  RigOptions rig;
  std::string pose = "rest", shape_path, texture_path, profile_dir;
  std::string out, grey_out, mask_out, depth_out, labels_out;
  int size = 256, width = 0, height = 0;
  ViewPlacement view;
  double fov = kDefaultVerticalFovDeg;
  std::string intrinsics;
  bool weak = false;
  std::string skin = "0.87,0.67,0.55", background = "0,0,0", light = "-0.35,0.45,1";
  Lighting lighting;
};

// The pose, shape, image size and camera.
void AddPoseAndCameraOptions(CLI::App& app, RenderArgs* a) {
  app.add_option(
         "--pose", a->pose,
         "Pose JSON file, a library entry (a-y, 1-5, relaxed, ...) or a basic pose")
      ->capture_default_str();
  app.add_option("--shape", a->shape_path, "Shape JSON file (default: the rig as drawn)");
  app.add_option("--profile", a->profile_dir,
                 "A user profile: its hand, shape and skin texture");
  app.add_option("--size", a->size, "Image width and height in pixels")
      ->capture_default_str();
  app.add_option("--width", a->width, "Image width (overrides --size)");
  app.add_option("--height", a->height, "Image height (overrides --size)");
  app.add_option("--yaw", a->view.yaw_deg, "Camera yaw about the vertical axis, degrees")
      ->capture_default_str();
  app.add_option("--pitch", a->view.pitch_deg, "Camera pitch, degrees")
      ->capture_default_str();
  app.add_option("--roll", a->view.roll_deg,
                 "Camera roll about the viewing axis, degrees")
      ->capture_default_str();
  app.add_option("--distance", a->view.distance_m,
                 "Camera distance from the palm, metres")
      ->capture_default_str();
  app.add_option("--fov", a->fov, "Vertical field of view, degrees")
      ->capture_default_str();
  app.add_option("--intrinsics", a->intrinsics,
                 "Pinhole intrinsics fx,fy,cx,cy in pixels (overrides --fov)");
  app.add_flag("--weak-perspective", a->weak,
               "Weak-perspective instead of perspective projection");
}

// The skin, background and light, and the images written.
void AddAppearanceAndOutputOptions(CLI::App& app, RenderArgs* a) {
  app.add_option("--skin", a->skin, "Skin colour r,g,b in 0..1")->capture_default_str();
  app.add_option("--texture", a->texture_path,
                 "Skin texture image through the rig's UVs");
  app.add_option("--background", a->background, "Background colour r,g,b in 0..1")
      ->capture_default_str();
  app.add_option("--light", a->light,
                 "Direction toward the light in camera coordinates x,y,z")
      ->capture_default_str();
  app.add_option("--ambient", a->lighting.ambient, "Ambient light")
      ->capture_default_str();
  app.add_option("--intensity", a->lighting.intensity, "Directional light intensity")
      ->capture_default_str();
  app.add_option("--out", a->out, "Colour image (PNG, JPEG, TIFF, ...)");
  app.add_option("--grey", a->grey_out, "Shaded grey image");
  app.add_option("--mask", a->mask_out, "Binary silhouette (255 on the hand)");
  app.add_option("--depth", a->depth_out,
                 "Depth in metres, float (EXR or TIFF); inf off the hand");
  app.add_option("--labels", a->labels_out,
                 "Part labels 0..16 (0 background, 1 palm, then phalanges)");
}

// The sizes, the camera's figures and the outputs, before anything is read;
// fills in width and height from size.
void CheckRenderArgs(RenderArgs& a) {
  if (a.out.empty() && a.grey_out.empty() && a.mask_out.empty() && a.depth_out.empty() &&
      a.labels_out.empty())
    throw OptionError(
        "--out: give at least one output (--out, --grey, --mask, --depth, --labels)");
  if (a.size < 1 || a.size > 8192)
    throw OptionError("--size: must be 1..8192, got " + std::to_string(a.size));
  if (a.width == 0) a.width = a.size;
  if (a.height == 0) a.height = a.size;
  if (a.width < 1 || a.width > 8192) throw OptionError("--width: must be 1..8192");
  if (a.height < 1 || a.height > 8192) throw OptionError("--height: must be 1..8192");
  if (!(a.fov > 1 && a.fov < 170))
    throw OptionError("--fov: must be between 1 and 170 degrees");
  if (!(a.view.distance_m > 0.01 && a.view.distance_m < 1000))
    throw OptionError("--distance: must be between 0.01 and 1000 metres");
  for (const std::string* path : {&a.out, &a.grey_out, &a.mask_out, &a.labels_out})
    if (!path->empty()) CheckImageOutput(*path);
  if (!a.depth_out.empty()) CheckImageOutput(a.depth_out, /*needs_float=*/true);
  for (const auto& [name, value] : {std::pair{"--yaw", a.view.yaw_deg},
                                    {"--pitch", a.view.pitch_deg},
                                    {"--roll", a.view.roll_deg}})
    if (!(std::abs(value) <= 360))
      throw OptionError(std::string(name) +
                        ": must be a number of degrees within [-360, 360]");
}

// The camera of --size/--width/--height, the view, --fov or --intrinsics.
Camera RenderCamera(const RenderArgs& a) {
  Camera camera =
      MakeCamera(a.width, a.height, a.view,
                 a.weak ? Projection::kWeakPerspective : Projection::kPerspective, a.fov);
  if (a.intrinsics.empty()) return camera;
  const std::vector<double> k = ParseNumberList(a.intrinsics, "--intrinsics");
  if (k.size() != 4 || !(k[0] > 0 && k[0] < 1e6) || !(k[1] > 0 && k[1] < 1e6) ||
      !(std::abs(k[2]) < 1e6) || !(std::abs(k[3]) < 1e6))
    throw OptionError(
        "--intrinsics: expected fx,fy,cx,cy in pixels (focal lengths positive)");
  camera.intrinsics.fx = k[0];
  camera.intrinsics.fy = k[1];
  camera.intrinsics.cx = k[2];
  camera.intrinsics.cy = k[3];
  return camera;
}

// The colours, the light, the texture, and a profile's shape, texture and hand.
void SetAppearance(RenderArgs& a, RenderRequest* request) {
  request->appearance.skin_rgb = ParseVec3(a.skin, "--skin");
  request->appearance.background_rgb = ParseVec3(a.background, "--background");
  for (double c :
       {request->appearance.skin_rgb.r, request->appearance.skin_rgb.g,
        request->appearance.skin_rgb.b, request->appearance.background_rgb.r,
        request->appearance.background_rgb.g, request->appearance.background_rgb.b})
    if (c < 0 || c > 1)
      throw OptionError("--skin/--background: colour values must be in 0..1");
  a.lighting.direction_in_cam = ParseVec3(a.light, "--light");
  request->lighting = a.lighting;
  if (!a.texture_path.empty())
    request->appearance.texture = std::make_shared<Image8>(ReadImage8(a.texture_path, 3));
  if (a.profile_dir.empty()) return;
  if (!a.shape_path.empty() || !a.texture_path.empty())
    throw OptionError(
        "--profile: gives the shape and texture; leave out --shape and --texture");
  const UserProfile profile = UserProfile::Read(a.profile_dir);
  request->shape = profile.shape;
  request->appearance.texture = std::make_shared<Image8>(profile.texture);
  a.rig.hand = SideName(profile.hand);
}

// The request the options make, checked (CheckRenderRequest).
RenderRequest MakeRenderRequest(RenderArgs& a) {
  RenderRequest request;
  request.pose = PoseFromNameOrFile(a.pose);
  if (!a.shape_path.empty()) request.shape = ReadShape(a.shape_path);
  request.camera = RenderCamera(a);
  SetAppearance(a, &request);
  auto bit = [](const std::string& path, RenderOutput output) {
    return path.empty() ? 0u : unsigned(output);
  };
  request.outputs = bit(a.out, kOutputColor) | bit(a.grey_out, kOutputGrey) |
                    bit(a.mask_out, kOutputMask) | bit(a.depth_out, kOutputDepth) |
                    bit(a.labels_out, kOutputLabels);
  CheckRenderRequest(request);
  return request;
}

}  // namespace

int RunRender(int argc, char** argv) {
  CLI::App app("Render the hand in one pose to images.", "sleight render");
  RenderArgs a;
  a.rig.AddTo(app);
  AddPoseAndCameraOptions(app, &a);
  AddAppearanceAndOutputOptions(app, &a);
  const FlagOfField flags{{"distance_m", "--distance"}, {"direction_in_cam", "--light"}};
  return RunCommand(app, argc, argv, flags, [&] {
    CheckRenderArgs(a);
    const RenderRequest request = MakeRenderRequest(a);
    const HandRig rig = a.rig.Load();
    Renderer renderer(rig);
    const RenderResult result = renderer.Render(request);
    if (!a.out.empty()) WriteImage(a.out, result.color);
    if (!a.grey_out.empty()) WriteImage(a.grey_out, result.grey);
    if (!a.mask_out.empty()) WriteImage(a.mask_out, result.mask);
    if (!a.depth_out.empty()) WriteImage(a.depth_out, result.depth);
    if (!a.labels_out.empty()) WriteImage(a.labels_out, result.labels);
    return 0;
  });
}

}  // namespace sleight::cli
