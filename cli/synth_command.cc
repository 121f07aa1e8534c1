// sleight synth: the per-user training database (synth itself, merge, sheet, export),
// a made-up profile (profile) and synthetic fingerspelling videos of known truth
// (sequence).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>

#include "anim/animate.h"
#include "cli/commands.h"
#include "cli/common.h"
#include "cli/track_options.h"
#include "eval/sequence_video.h"
#include "fit/user_profile.h"
#include "models/collision.h"
#include "models/rig_loader.h"
#include "render/contact_sheet.h"
#include "synth/database.h"
#include "synth/dataset_export.h"
#include "synth/generator.h"
#include "synth/sequence.h"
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
  CLI::App app(
      "Generate a training database for a user profile: letters x views x perturbations.",
      "sleight synth");
  std::string profile_dir, out, report, shard;
  DatabaseOptions database;
  app.add_option("--profile", profile_dir, "The user profile folder (sleight fit)")
      ->required();
  app.add_option("--out", out, "The database folder")->required();
  database.AddTo(app);
  app.add_option("--threads", database.synth.threads, "Render threads (0: one per core)")
      ->capture_default_str();
  app.add_option("--shard", shard,
                 "Write part i of N (i/N); join the parts with sleight synth merge");
  app.add_option("--report", report, "Write counts and speed as JSON");
  app.add_option("--chunk-size", database.synth.chunk_size,
                 "Samples per chunk file (the unit of resuming)")
      ->capture_default_str();
  FlagOfField flags = DatabaseOptions::Flags();
  flags.push_back({"shard_index", "--shard"});
  return RunCommand(app, argc, argv, flags, [&] {
    SynthOptions options = database.Resolve();
    ParseShard(shard, &options);
    options.Check();
    if (!report.empty()) CheckWritable(report);
    CheckWritableFolder(out);
    PoseLibrary library = database.Library();
    const UserProfile profile = UserProfile::Read(profile_dir);
    AddProfileForms(profile, &library, &options);  // sleight enroll's
    const HandRig rig = LoadDefaultRig(profile.hand);
    // The total from the generator: this shard's samples, exactly.
    std::unique_ptr<Progress> bar;
    const SynthReport r =
        GenerateDatabase(rig, profile, library, options, out, [&](long done, long total) {
          if (!bar) bar = std::make_unique<Progress>("synth", total);
          bar->Set(done);
        });
    if (bar) bar->Finish();
    std::printf(
        "%ld samples in %s (%ld rendered now, %d chunks kept from an earlier run), %.0f "
        "samples/s\n",
        r.samples, out.c_str(), r.rendered, r.chunks_kept, r.samples_per_s);
    if (!report.empty())
      WriteJsonFile(report, Json{{"samples", r.samples},
                                 {"rendered", r.rendered},
                                 {"chunks_written", r.chunks_written},
                                 {"chunks_kept", r.chunks_kept},
                                 {"seconds", r.seconds},
                                 {"samples_per_s", r.samples_per_s}});
    return 0;
  });
}

int RunMerge(int argc, char** argv) {
  CLI::App app("Join shard folders (sleight synth --shard i/N) into one database.",
               "sleight synth merge");
  std::vector<std::string> parts;
  std::string out;
  app.add_option("parts", parts, "The shard folders")->required();
  app.add_option("--out", out, "The database folder to write")->required();
  return RunCommand(app, argc, argv, [&] {
    CheckWritableFolder(out);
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
  app.add_option("--seed", seed, "Which random samples")
      ->capture_default_str()
      ->check(SeedCheck());
  return RunCommand(app, argc, argv, [&] {
    CheckWritable(out);
    if (per_letter < 1 || per_letter > 64)
      throw OptionError("--per-letter: must be 1..64");
    const DatabaseReader reader(db);
    WriteImage(out, DatabaseSheet(reader, per_letter, seed, db));
    return 0;
  });
}

void ParseSize(const std::string& text, SequenceOptions* options) {
  const std::vector<double> v = ParseNumberList(text, "--size");
  if (v.size() != 2 || v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]))
    throw OptionError("--size: expected WIDTH,HEIGHT in pixels, e.g. 640,480, got '" +
                      text + "'");
  options->width = int(v[0]);
  options->height = int(v[1]);
}

// synth sequence's options, as typed.
struct SequenceArgs {
  SequenceOptions options;
  std::string profile_dir, out, truth_path, labels_path, frames_dir, size = "640,480";
  unsigned profile_seed = 1;
};

void AddSequenceOptions(CLI::App& app, SequenceArgs* a) {
  app.add_option("--word", a->options.word,
                 "The letters to sign (the 24 static letters a-y without j)")
      ->capture_default_str();
  app.add_option("--profile", a->profile_dir,
                 "The user profile folder (default: a made-up hand, --profile-seed)");
  app.add_option("--profile-seed", a->profile_seed,
                 "Seed of the made-up right hand without --profile")
      ->capture_default_str();
  app.add_option("--out", a->out, "The video (.mp4: mp4v, .avi: MJPG)")->required();
  app.add_option("--truth", a->truth_path,
                 "Write every frame's pose, label and the camera as JSON");
  app.add_option("--labels", a->labels_path,
                 "Write one line per frame: its letter, or - in a transition");
  app.add_option("--frames", a->frames_dir,
                 "Also write each frame as DIR/frame-NNNNNN.png");
  app.add_option("--size", a->size, "WIDTH,HEIGHT in pixels")->capture_default_str();
  app.add_option("--fps", a->options.fps, "Frames a second")->capture_default_str();
  app.add_option("--hold", a->options.hold_frames, "Frames each letter is held")
      ->capture_default_str();
  app.add_option("--transition", a->options.transition_frames,
                 "Frames between two letters")
      ->capture_default_str();
  app.add_option("--lead", a->options.lead_frames,
                 "Extra frames of the first letter at the start and the last at the end")
      ->capture_default_str();
  app.add_option("--yaw-range", a->options.yaw_range_deg,
                 "Slow out-of-plane drift within +- degrees")
      ->capture_default_str();
  app.add_option("--roll-range", a->options.roll_range_deg,
                 "Slow in-plane drift within +- degrees")
      ->capture_default_str();
  app.add_option("--drift", a->options.translation_px,
                 "Slow drift of the hand in the image within +- pixels")
      ->capture_default_str();
  app.add_option("--distance", a->options.distance_m, "Camera to palm, metres")
      ->capture_default_str();
  app.add_option("--perturbation", a->options.perturbation_scale,
                 "Per-letter finger variation, a fraction of the database's (0: none)")
      ->capture_default_str();
  app.add_option("--noise", a->options.noise_sigma, "Camera noise sigma, grey levels")
      ->capture_default_str();
  app.add_option("--seed", a->options.seed, "Seed of every random choice")
      ->capture_default_str()
      ->check(SeedCheck());
}

// The options as the library takes them, checked before any file is read.
SequenceVideoOptions SequenceVideoOfArgs(SequenceArgs& a) {
  ParseSize(a.size, &a.options);
  for (char& c : a.options.word)
    c = char(std::tolower(static_cast<unsigned char>(c)));  // "Today" too
  SequenceVideoOptions o;
  o.sequence = a.options;
  o.out = a.out;
  o.frames_dir = a.frames_dir;
  o.labels = a.labels_path;
  o.truth = a.truth_path;
  o.Check();
  return o;
}

int Sequence(SequenceArgs& a) {
  const SequenceVideoOptions o = SequenceVideoOfArgs(a);
  const UserProfile profile = a.profile_dir.empty()
                                  ? SyntheticProfile(Side::kRight, a.profile_seed)
                                  : UserProfile::Read(a.profile_dir);
  const HandRig rig = LoadDefaultRig(profile.hand);
  std::unique_ptr<Progress> bar;
  const SequenceVideoSummary s =
      WriteSequenceVideo(rig, profile, o, [&](long, long total) {
        if (!bar) bar = std::make_unique<Progress>("sequence", total);
        bar->Add();
      });
  if (bar) bar->Finish();
  std::printf("%s\n", s.OneLine().c_str());
  return 0;
}

int RunSequence(int argc, char** argv) {
  CLI::App app(
      "Render a fingerspelled word as a video, with every frame's true pose and letter.",
      "sleight synth sequence");
  SequenceArgs a;
  AddSequenceOptions(app, &a);
  const FlagOfField flags{{"hold_frames", "--hold"},
                          {"transition_frames", "--transition"},
                          {"lead_frames", "--lead"},
                          {"width", "--size"},
                          {"height", "--size"},
                          {"yaw_range_deg", "--yaw-range"},
                          {"roll_range_deg", "--roll-range"},
                          {"translation_px", "--drift"},
                          {"distance_m", "--distance"},
                          {"noise_sigma", "--noise"},
                          {"perturbation_scale", "--perturbation"}};
  return RunCommand(app, argc, argv, flags, [&] { return Sequence(a); });
}

int RunSynthExport(int argc, char** argv) {
  CLI::App app(
      "Export a database as a dataset other tools read: PNG images and one JSON per "
      "sample (folder), "
      "COCO keypoint JSON (coco) or WebDataset tar shards (wds), with each sample's "
      "named parameters, "
      "camera matrix and 21 keypoints.",
      "sleight synth export");
  std::string db, out, format = "folder", profile_dir;
  DatasetExportOptions options;
  app.add_option("db", db, "The database folder")->required();
  app.add_option("--out", out, "The dataset folder to write (must not exist)")
      ->required();
  app.add_option("--format", format, "folder, coco or wds")->capture_default_str();
  app.add_flag(
      "--rgb", options.rgb,
      "Colour images too, rendered again with the profile's texture (needs --profile)");
  app.add_flag("--depth", options.depth,
               "Depth images too (16-bit PNG, 0.1 mm a unit, 0 off the hand)");
  app.add_flag("--labels", options.labels,
               "Part-label images too (0 off the hand, models/joints.h)");
  app.add_option("--profile", profile_dir,
                 "The profile the database was rendered with (for --rgb)");
  app.add_option("--threads", options.threads, "Render threads (0: one per core)")
      ->capture_default_str();
  return RunCommand(app, argc, argv, [&] {
    options.format = ParseDatasetFormat(format);
    options.Check();
    const UserProfile profile =
        profile_dir.empty() ? UserProfile{} : UserProfile::Read(profile_dir);
    const HandRig rig = LoadDefaultRig(DatabaseHand(db));
    std::unique_ptr<Progress> bar;
    const DatasetExportSummary summary =
        ExportDataset(rig, db, profile_dir.empty() ? nullptr : &profile.texture, options,
                      out, [&](long done, long total) {
                        if (!bar) bar = std::make_unique<Progress>("export", total);
                        bar->Set(done);
                      });
    if (bar) bar->Finish();
    std::printf(
        "%ld samples of %s as a %s dataset in %s (%d of %d parts kept from an earlier "
        "run), %.0f samples/s\n",
        summary.samples, db.c_str(), DatasetFormatName(options.format), out.c_str(),
        summary.parts_kept, summary.parts, summary.samples_per_s);
    return 0;
  });
}

int RunSynthProfile(int argc, char** argv) {
  CLI::App app(
      "Write a made-up user profile (a random skin texture on the rig's shape), for "
      "trying the "
      "pipeline without a photo.",
      "sleight synth profile");
  std::string out, hand = "right";
  unsigned seed = 1;
  app.add_option("--out", out, "The profile folder")->required();
  app.add_option("--seed", seed, "Seed of the texture")
      ->capture_default_str()
      ->check(SeedCheck());
  app.add_option("--hand", hand, "left or right")->capture_default_str();
  return RunCommand(app, argc, argv, [&] {
    if (hand != "left" && hand != "right")
      throw OptionError("--hand: expected left or right, got '" + hand + "'");
    SyntheticProfile(hand == "left" ? Side::kLeft : Side::kRight, seed).Write(out);
    std::printf("synth profile: wrote %s\n", out.c_str());
    return 0;
  });
}

}  // namespace

int RunSynth(int argc, char** argv) {
  if (argc >= 2 && !std::strcmp(argv[1], "profile"))
    return RunSynthProfile(argc - 1, argv + 1);
  if (argc >= 2 && !std::strcmp(argv[1], "merge")) return RunMerge(argc - 1, argv + 1);
  if (argc >= 2 && !std::strcmp(argv[1], "sheet"))
    return RunSynthSheet(argc - 1, argv + 1);
  if (argc >= 2 && !std::strcmp(argv[1], "export"))
    return RunSynthExport(argc - 1, argv + 1);
  if (argc >= 2 && !std::strcmp(argv[1], "sequence"))
    return RunSequence(argc - 1, argv + 1);
  return RunGenerate(argc, argv);
}

}  // namespace sleight::cli
