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

int RunRender(int argc, char** argv) {
  CLI::App app("Render the hand in one pose to images.", "sleight render");
  RigOptions rig_options;
  rig_options.AddTo(app);
  std::string pose_arg = "rest", shape_path, texture_path, profile_dir;
  std::string out, grey_out, mask_out, depth_out, labels_out;
  int size = 256, width = 0, height = 0;
  ViewPlacement view;
  double fov = kDefaultVerticalFovDeg;
  std::string intrinsics;
  bool weak = false;
  std::string skin = "0.87,0.67,0.55", background = "0,0,0", light = "-0.35,0.45,1";
  Lighting lighting;
  app.add_option(
         "--pose", pose_arg,
         "Pose JSON file, a library entry (a-y, 1-5, relaxed, ...) or a basic pose")
      ->capture_default_str();
  app.add_option("--shape", shape_path, "Shape JSON file (default: the rig as drawn)");
  app.add_option("--profile", profile_dir,
                 "A user profile: its hand, shape and skin texture");
  app.add_option("--size", size, "Image width and height in pixels")
      ->capture_default_str();
  app.add_option("--width", width, "Image width (overrides --size)");
  app.add_option("--height", height, "Image height (overrides --size)");
  app.add_option("--yaw", view.yaw_deg, "Camera yaw about the vertical axis, degrees")
      ->capture_default_str();
  app.add_option("--pitch", view.pitch_deg, "Camera pitch, degrees")
      ->capture_default_str();
  app.add_option("--roll", view.roll_deg, "Camera roll about the viewing axis, degrees")
      ->capture_default_str();
  app.add_option("--distance", view.distance_m, "Camera distance from the palm, metres")
      ->capture_default_str();
  app.add_option("--fov", fov, "Vertical field of view, degrees")->capture_default_str();
  app.add_option("--intrinsics", intrinsics,
                 "Pinhole intrinsics fx,fy,cx,cy in pixels (overrides --fov)");
  app.add_flag("--weak-perspective", weak,
               "Weak-perspective instead of perspective projection");
  app.add_option("--skin", skin, "Skin colour r,g,b in 0..1")->capture_default_str();
  app.add_option("--texture", texture_path, "Skin texture image through the rig's UVs");
  app.add_option("--background", background, "Background colour r,g,b in 0..1")
      ->capture_default_str();
  app.add_option("--light", light,
                 "Direction toward the light in camera coordinates x,y,z")
      ->capture_default_str();
  app.add_option("--ambient", lighting.ambient, "Ambient light")->capture_default_str();
  app.add_option("--intensity", lighting.intensity, "Directional light intensity")
      ->capture_default_str();
  app.add_option("--out", out, "Colour image (PNG, JPEG, TIFF, ...)");
  app.add_option("--grey", grey_out, "Shaded grey image");
  app.add_option("--mask", mask_out, "Binary silhouette (255 on the hand)");
  app.add_option("--depth", depth_out,
                 "Depth in metres, float (EXR or TIFF); inf off the hand");
  app.add_option("--labels", labels_out,
                 "Part labels 0..16 (0 background, 1 palm, then phalanges)");

  const FlagOfField flags{{"distance_m", "--distance"}, {"direction_in_cam", "--light"}};
  return RunCommand(app, argc, argv, flags, [&] {
    if (out.empty() && grey_out.empty() && mask_out.empty() && depth_out.empty() &&
        labels_out.empty())
      throw OptionError(
          "--out: give at least one output (--out, --grey, --mask, --depth, --labels)");
    if (size < 1 || size > 8192)
      throw OptionError("--size: must be 1..8192, got " + std::to_string(size));
    if (width == 0) width = size;
    if (height == 0) height = size;
    if (width < 1 || width > 8192) throw OptionError("--width: must be 1..8192");
    if (height < 1 || height > 8192) throw OptionError("--height: must be 1..8192");
    if (!(fov > 1 && fov < 170))
      throw OptionError("--fov: must be between 1 and 170 degrees");
    if (!(view.distance_m > 0.01 && view.distance_m < 1000))
      throw OptionError("--distance: must be between 0.01 and 1000 metres");
    for (const std::string* path : {&out, &grey_out, &mask_out, &labels_out})
      if (!path->empty()) CheckImageOutput(*path);
    if (!depth_out.empty()) CheckImageOutput(depth_out, /*needs_float=*/true);
    for (const auto& [name, value] : {std::pair{"--yaw", view.yaw_deg},
                                      {"--pitch", view.pitch_deg},
                                      {"--roll", view.roll_deg}})
      if (!(std::abs(value) <= 360))
        throw OptionError(std::string(name) +
                          ": must be a number of degrees within [-360, 360]");

    RenderRequest request;
    request.pose = PoseFromNameOrFile(pose_arg);
    if (!shape_path.empty()) request.shape = ReadShape(shape_path);
    request.camera =
        MakeCamera(width, height, view,
                   weak ? Projection::kWeakPerspective : Projection::kPerspective, fov);
    if (!intrinsics.empty()) {
      const std::vector<double> k = ParseNumberList(intrinsics, "--intrinsics");
      if (k.size() != 4 || !(k[0] > 0 && k[0] < 1e6) || !(k[1] > 0 && k[1] < 1e6) ||
          !(std::abs(k[2]) < 1e6) || !(std::abs(k[3]) < 1e6))
        throw OptionError(
            "--intrinsics: expected fx,fy,cx,cy in pixels (focal lengths positive)");
      request.camera.intrinsics.fx = k[0];
      request.camera.intrinsics.fy = k[1];
      request.camera.intrinsics.cx = k[2];
      request.camera.intrinsics.cy = k[3];
    }
    request.appearance.skin_rgb = ParseVec3(skin, "--skin");
    request.appearance.background_rgb = ParseVec3(background, "--background");
    for (double c :
         {request.appearance.skin_rgb.r, request.appearance.skin_rgb.g,
          request.appearance.skin_rgb.b, request.appearance.background_rgb.r,
          request.appearance.background_rgb.g, request.appearance.background_rgb.b})
      if (c < 0 || c > 1)
        throw OptionError("--skin/--background: colour values must be in 0..1");
    lighting.direction_in_cam = ParseVec3(light, "--light");
    request.lighting = lighting;
    if (!texture_path.empty())
      request.appearance.texture = std::make_shared<Image8>(ReadImage8(texture_path, 3));
    if (!profile_dir.empty()) {
      if (!shape_path.empty() || !texture_path.empty())
        throw OptionError(
            "--profile: gives the shape and texture; leave out --shape and --texture");
      const UserProfile profile = UserProfile::Read(profile_dir);
      request.shape = profile.shape;
      request.appearance.texture = std::make_shared<Image8>(profile.texture);
      rig_options.hand = SideName(profile.hand);
    }
    auto bit = [](const std::string& path, RenderOutput output) {
      return path.empty() ? 0u : unsigned(output);
    };
    request.outputs = bit(out, kOutputColor) | bit(grey_out, kOutputGrey) |
                      bit(mask_out, kOutputMask) | bit(depth_out, kOutputDepth) |
                      bit(labels_out, kOutputLabels);
    CheckRenderRequest(request);

    const HandRig rig = rig_options.Load();
    Renderer renderer(rig);
    const RenderResult result = renderer.Render(request);
    if (!out.empty()) WriteImage(out, result.color);
    if (!grey_out.empty()) WriteImage(grey_out, result.grey);
    if (!mask_out.empty()) WriteImage(mask_out, result.mask);
    if (!depth_out.empty()) WriteImage(depth_out, result.depth);
    if (!labels_out.empty()) WriteImage(labels_out, result.labels);
    return 0;
  });
}

}  // namespace sleight::cli
