// sleight sheet: a contact sheet of poses times views.
#include <filesystem>

#include "cli/commands.h"
#include "cli/common.h"
#include "models/basic_poses.h"
#include "render/contact_sheet.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/strings.h"

namespace sleight::cli {

int RunSheet(int argc, char** argv) {
  CLI::App app("Render a contact sheet: one row per pose, one column per view.",
               "sleight sheet");
  RigOptions rig_options;
  rig_options.AddTo(app);
  std::string poses_arg = "rest,open,relaxed,fist,point", views_arg = "-40,0,40",
              shape_path, out;
  PoseSheetOptions options;
  app.add_option("--poses", poses_arg, "Comma-separated pose files or basic poses")
      ->capture_default_str();
  app.add_option("--views", views_arg, "Comma-separated camera yaw angles, degrees")
      ->capture_default_str();
  app.add_option("--pitch", options.pitch_deg, "Camera pitch for every view, degrees")
      ->capture_default_str();
  app.add_option("--size", options.tile_size, "Tile size in pixels")
      ->capture_default_str();
  app.add_option("--shape", shape_path, "Shape JSON file");
  app.add_option("--threads", options.threads, "Render threads (0: one per core)")
      ->capture_default_str();
  app.add_option("--out", out, "The sheet image (PNG, JPEG, ...)")->required();

  const FlagOfField flags{
      {"yaw_views_deg", "--views"}, {"pitch_deg", "--pitch"}, {"tile_size", "--size"}};
  return RunCommand(app, argc, argv, flags, [&] {
    CheckWritable(out);
    options.yaw_views_deg = ParseNumberList(views_arg, "--views");
    if (!shape_path.empty()) options.shape = ReadShape(shape_path);
    if (options.threads < 0 || options.threads > 256)
      throw OptionError("--threads: must be 0..256");
    std::vector<NamedPose> poses;
    for (const std::string& item : SplitString(poses_arg, ',')) {
      if (item.empty()) throw OptionError("--poses: empty pose name");
      poses.push_back(
          {std::filesystem::path(item).stem().string(), PoseFromNameOrFile(item)});
    }
    options.Check();
    const HandRig rig = rig_options.Load();
    WriteImage(out, RenderPoseSheet(rig, poses, options,
                                    std::string(SideName(rig.side)) + " hand"));
    return 0;
  });
}

}  // namespace sleight::cli
