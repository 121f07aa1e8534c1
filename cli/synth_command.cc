// sleight synth: the per-user training database (generate, merge, sheet).
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

#include "cli/commands.h"
#include "cli/common.h"
#include "fit/user_profile.h"
#include "models/rig_loader.h"
#include "render/contact_sheet.h"
#include "synth/database.h"
#include "synth/generator.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/json_file.h"
#include "util/progress.h"
#include "util/strings.h"

namespace sleight::cli {
namespace {

void ParseShard(const std::string& text, SynthOptions* options) {
  if (text.empty()) return;
  const std::vector<std::string> parts = SplitString(text, '/');
  char* end = nullptr;
  if (parts.size() == 2) {
    options->shard_index = int(std::strtol(parts[0].c_str(), &end, 10));
    if (*end == '\0') options->shard_count = int(std::strtol(parts[1].c_str(), &end, 10));
  }
  if (parts.size() != 2 || *end != '\0' || parts[0].empty() || parts[1].empty())
    throw OptionError("--shard: expected i/N, e.g. 0/4, got '" + text + "'");
}

int RunGenerate(int argc, char** argv) {
  CLI::App app("Generate a training database for a user profile: letters x views x perturbations.",
               "sleight synth");
  std::string profile_dir, out, report, letters_arg, pitches = "0", shard, library_path;
  SynthOptions options;
  app.add_option("--profile", profile_dir, "The user profile folder (sleight fit)")->required();
  app.add_option("--out", out, "The database folder")->required();
  app.add_option("--per-view", options.per_view, "Perturbations per letter and view")->capture_default_str();
  app.add_option("--views", options.views, "Yaw angles over +- --yaw-range")->capture_default_str();
  app.add_option("--yaw-range", options.yaw_range_deg, "Degrees either side of the front")->capture_default_str();
  app.add_option("--pitches", pitches, "Comma-separated camera pitches (a yaw x pitch grid)")->capture_default_str();
  app.add_option("--letters", letters_arg, "Comma-separated library entries (default: the 24 letters)");
  app.add_option("--library", library_path, "A pose library file to add to the built-in one");
  app.add_option("--size", options.size, "Image width and height")->capture_default_str();
  app.add_option("--seed", options.seed, "Seed of every random choice")->capture_default_str();
  app.add_option("--threads", options.threads, "Render threads (0: one per core)")->capture_default_str();
  app.add_option("--shard", shard, "Write part i of N (i/N); join the parts with sleight synth merge");
  app.add_option("--report", report, "Write counts and speed as JSON");
  app.add_option("--chunk-size", options.chunk_size, "Samples per chunk file (the unit of resuming)")->capture_default_str();
  PerturbationOptions& p = options.perturbation;
  app.add_option("--group-sigma", p.group_sigma_deg, "Flexion shared by fingers that curl alike, degrees")->capture_default_str();
  app.add_option("--joint-sigma", p.joint_sigma_deg, "Independent flexion per joint, degrees")->capture_default_str();
  app.add_option("--thumb-sigma", p.thumb_sigma_deg, "Per thumb DoF, degrees")->capture_default_str();
  app.add_option("--shape-sigma", p.shape_sigma, "Per shape multiplier, relative")->capture_default_str();
  app.add_option("--light-angle", p.light_angle_deg, "Light direction jitter, degrees")->capture_default_str();
  app.add_option("--skin-jitter", p.skin_jitter, "Skin tone jitter per channel, relative")->capture_default_str();
  app.add_option("--noise", p.noise_sigma_max, "Camera noise up to this sigma, grey levels")->capture_default_str();
  app.add_option("--defocus", p.defocus_sigma_max, "Defocus blur up to this sigma, pixels")->capture_default_str();
  app.add_option("--motion-blur", p.motion_blur_max_px, "Motion blur up to this length, pixels")->capture_default_str();
  app.add_option("--roll", p.roll_deg, "In-plane rotation within +- degrees")->capture_default_str();
  app.add_option("--scale-jitter", p.scale_jitter, "Camera distance jitter, relative")->capture_default_str();
  return RunCommand(app, argc, argv, [&] {
    options.pitches_deg = ParseNumberList(pitches, "--pitches");
    if (!letters_arg.empty()) options.letters = SplitString(letters_arg, ',');
    ParseShard(shard, &options);
    options.Check();
    if (!report.empty()) CheckWritable(report);
    const PoseLibrary library = LoadPoseLibrary(library_path);
    for (const std::string& l : options.letters)
      if (!library.Has(l)) throw OptionError("--letters: the pose library has no entry '" + l + "'");
    const UserProfile profile = UserProfile::Read(profile_dir);
    const HandRig rig = LoadDefaultRig(profile.hand);
    Progress bar("synth", options.total_samples() / options.shard_count + 1);
    long last = 0;
    const SynthReport r = GenerateDatabase(rig, profile, library, options, out, [&](long done, long total) {
      bar.Add(done - last);
      last = done;
    });
    bar.Finish();
    std::printf("%ld samples in %s (%ld rendered now, %d chunks kept from an earlier run), %.0f samples/s\n",
                r.samples, out.c_str(), r.rendered, r.chunks_kept, r.samples_per_s);
    if (!report.empty())
      WriteJsonFile(report, Json{{"samples", r.samples}, {"rendered", r.rendered},
                                 {"chunks_written", r.chunks_written}, {"chunks_kept", r.chunks_kept},
                                 {"seconds", r.seconds}, {"samples_per_s", r.samples_per_s}});
    return 0;
  });
}

int RunMerge(int argc, char** argv) {
  CLI::App app("Join shard folders (sleight synth --shard i/N) into one database.", "sleight synth merge");
  std::vector<std::string> parts;
  std::string out;
  app.add_option("parts", parts, "The shard folders")->required();
  app.add_option("--out", out, "The database folder to write")->required();
  return RunCommand(app, argc, argv, [&] {
    MergeShards(parts, out);
    std::printf("merged %zu shard folders into %s\n", parts.size(), out.c_str());
    return 0;
  });
}

int RunSynthSheet(int argc, char** argv) {
  CLI::App app("A contact sheet of random samples per letter.", "sleight synth sheet");
  std::string db, out;
  int per_letter = 6;
  uint64_t seed = 1;
  app.add_option("db", db, "The database folder")->required();
  app.add_option("--out", out, "The sheet image")->required();
  app.add_option("--per-letter", per_letter, "Samples per letter")->capture_default_str();
  app.add_option("--seed", seed, "Which random samples")->capture_default_str();
  return RunCommand(app, argc, argv, [&] {
    CheckWritable(out);
    if (per_letter < 1 || per_letter > 64) throw OptionError("--per-letter: must be 1..64");
    const DatabaseReader reader(db);
    WriteImage(out, DatabaseSheet(reader, per_letter, seed, db));
    return 0;
  });
}

}  // namespace

int RunSynth(int argc, char** argv) {
  if (argc >= 2 && !std::strcmp(argv[1], "merge")) return RunMerge(argc - 1, argv + 1);
  if (argc >= 2 && !std::strcmp(argv[1], "sheet")) return RunSynthSheet(argc - 1, argv + 1);
  return RunGenerate(argc, argv);
}

}  // namespace sleight::cli
