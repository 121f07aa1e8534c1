// sleight letters sheet: every letter of the library rendered and labelled.
#include <cstdio>

#include "cli/commands.h"
#include "cli/common.h"
#include "models/pose_library.h"
#include "render/contact_sheet.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/strings.h"

namespace sleight::cli {

int RunLettersSheet(int argc, char** argv) {
  CLI::App app(
      "Every letter of the library rendered and labelled (the paper's figure 2).",
      "sleight letters sheet");
  RigOptions rig_options;
  rig_options.AddTo(app);
  std::string out, views = "-40,0,40", library_path, names_arg;
  PoseSheetOptions options;
  options.tile_size = 128;
  app.add_option("--out", out, "The sheet image")->required();
  app.add_option("--views", views, "Camera yaw angles, degrees")->capture_default_str();
  app.add_option("--pitch", options.pitch_deg, "Camera pitch, degrees")
      ->capture_default_str();
  app.add_option("--size", options.tile_size, "Tile size in pixels")
      ->capture_default_str();
  app.add_option("--library", library_path,
                 "A pose library file to add to the built-in one");
  app.add_option("--poses", names_arg,
                 "Comma-separated entry names (default: the 24 letters)");
  const FlagOfField flags{
      {"yaw_views_deg", "--views"}, {"pitch_deg", "--pitch"}, {"tile_size", "--size"}};
  return RunCommand(app, argc, argv, flags, [&] {
    CheckWritable(out);
    options.yaw_views_deg = ParseNumberList(views, "--views");
    options.Check();
    const PoseLibrary library = LoadPoseLibrary(library_path);
    const std::vector<std::string> names =
        names_arg.empty() ? StaticLetters() : SplitString(names_arg, ',');
    std::vector<NamedPose> poses;
    for (const std::string& name : names) {
      try {
        poses.push_back({name, library.Get(name).pose});
      } catch (const OptionError&) {
        throw OptionError("--poses: the library has no entry '" + name + "'");
      }
    }
    const HandRig rig = rig_options.Load();
    WriteImage(out, RenderPoseSheet(rig, poses, options, "fingerspelling letters"));
    return 0;
  });
}

}  // namespace sleight::cli
