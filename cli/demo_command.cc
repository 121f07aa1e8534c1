// sleight demo: the main job on a built-in default. Until the tracking and
// animation stages exist it draws the renderer's contact sheets (both hands,
// basic poses, five views), the 24 letters from three views and one set of
// render outputs; fits a profile to a rendered photo of a made-up hand; and
// generates a small training database for it.
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/common.h"
#include "fit/photo_fit.h"
#include "fit/synthetic_photo.h"
#include "models/basic_poses.h"
#include "synth/generator.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "render/contact_sheet.h"
#include "render/renderer.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight::cli {
namespace fs = std::filesystem;

int RunDemo(int argc, char** argv) {
  CLI::App app("Run the pipeline on its built-in default and write the results to a folder.",
               "sleight demo");
  std::string out_dir = "demo-out";
  int threads = 0;
  app.add_option("--out", out_dir, "Folder for the results")->capture_default_str();
  app.add_option("--threads", threads, "Render threads (0: one per core)")->capture_default_str();
  unsigned seed = 1;
  app.add_option("--seed", seed, "Seed of the made-up hand and the database")->capture_default_str();

  return RunCommand(app, argc, argv, [&] {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw FileError(out_dir, "cannot create the folder: " + ec.message());
    std::vector<NamedPose> poses;
    for (const std::string& name : BasicPoseNames()) poses.push_back({name, BasicPose(name)});
    PoseSheetOptions options;
    options.threads = threads;
    options.yaw_views_deg = {-40, -20, 0, 20, 40};
    for (Side side : {Side::kRight, Side::kLeft}) {
      const HandRig rig = LoadDefaultRig(side);
      const std::string path = (fs::path(out_dir) / (std::string("sheet-") + SideName(side) + ".png")).string();
      WriteImage(path, RenderPoseSheet(rig, poses, options, std::string(SideName(side)) + " hand"));
      std::printf("wrote %s\n", path.c_str());
    }
    const HandRig rig = LoadDefaultRig(Side::kRight);
    std::vector<NamedPose> letters;
    for (const std::string& name : StaticLetters()) letters.push_back({name, PoseLibrary::Builtin().Get(name).pose});
    PoseSheetOptions letter_options;
    letter_options.threads = threads;
    const std::string letters_path = (fs::path(out_dir) / "letters.png").string();
    WriteImage(letters_path, RenderPoseSheet(rig, letters, letter_options, "fingerspelling letters"));
    std::printf("wrote %s\n", letters_path.c_str());
    Renderer renderer(rig);
    RenderRequest request;
    request.pose = BasicPose("relaxed");
    request.camera = MakeCamera(256, 256, ViewPlacement{.yaw_deg = 20});
    request.outputs = kOutputColor | kOutputMask | kOutputDepth | kOutputLabels;
    const RenderResult result = renderer.Render(request);
    const fs::path dir(out_dir);
    WriteImage((dir / "relaxed.png").string(), result.color);
    WriteImage((dir / "relaxed-mask.png").string(), result.mask);
    WriteImage((dir / "relaxed-depth.exr").string(), result.depth);
    WriteImage((dir / "relaxed-labels.png").string(), result.labels);
    std::printf("wrote %s/relaxed{,-mask,-labels}.png and relaxed-depth.exr\n", out_dir.c_str());

    // A photo of a made-up hand, fitted into a profile.
    const SyntheticPhoto photo = MakeSyntheticPhoto(rig, PoseLibrary::Builtin().Get("5").pose,
                                                    PhotoCamera{}, SyntheticPhotoOptions{}, seed);
    const std::string photo_path = (dir / "photo.png").string();
    WriteImage(photo_path, photo.rgb);
    FitProfileOptions fit_options;
    fit_options.rig = &rig;
    fit_options.library = &PoseLibrary::Builtin();
    const FitProfileResult fitted = FitProfileFromPhoto(photo_path, fit_options);
    const std::string profile_dir = (dir / "profile").string();
    fitted.profile.Write(profile_dir);
    WriteImage((dir / "profile" / "overlay.png").string(),
               DrawFitOverlay(fitted.photo, fitted.fit.fitted_mask, fitted.photo_mask));
    std::printf("fit %s: %s\n", photo_path.c_str(), fitted.fit.summary.OneLine().c_str());
    std::printf("  true scale %.3f, fitted %.3f; wrote %s (profile.json, texture.png, overlay.png)\n",
                photo.shape.scale, fitted.profile.shape.scale, profile_dir.c_str());

    // A small training database for that profile, and a look at it.
    SynthOptions synth;
    synth.per_view = 2;
    synth.seed = seed;
    synth.threads = threads;
    const std::string db = (dir / "db").string();
    fs::remove_all(db, ec);  // the demo's own folder: made anew each run
    const SynthReport report = GenerateDatabase(rig, fitted.profile, PoseLibrary::Builtin(), synth, db);
    const std::string db_sheet = (dir / "db-sheet.png").string();
    WriteImage(db_sheet, DatabaseSheet(DatabaseReader(db), 6, seed, "training samples"));
    std::printf("synth: %ld samples in %s, %.0f samples/s; wrote %s\n", report.samples, db.c_str(),
                report.samples_per_s, db_sheet.c_str());
    return 0;
  });
}

}  // namespace sleight::cli
