// sleight: one binary, one subcommand per job.
#include <cstdio>
#include <cstring>
#include <string>

#include "cli/commands.h"
#include "util/process_defaults.h"

namespace {

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* help;
};

constexpr Command kCommands[] = {
    {"demo", sleight::cli::RunDemo, "run the pipeline on the built-in default"},
    {"render", sleight::cli::RunRender, "render the hand in one pose"},
    {"sheet", sleight::cli::RunSheet, "render a contact sheet of poses and views"},
    {"letters", sleight::cli::RunLetters,
     "the pose library: letters sheet, check, fit, convert"},
    {"fit", sleight::cli::RunFit, "fit a user profile to one photo of the open hand"},
    {"enroll", sleight::cli::RunEnroll,
     "keep the user's own letter forms, fitted to their labelled photos, in their "
     "profile"},
    {"eval", sleight::cli::RunEval,
     "evaluate on real photos and videos (eval fit, eval letters, eval video)"},
    {"synth", sleight::cli::RunSynth,
     "training databases, datasets and test videos (synth, merge, sheet, export, "
     "sequence, profile)"},
    {"train", sleight::cli::RunTrainCommand,
     "train the tracker's model on a database or photos"},
    {"classify", sleight::cli::RunClassifyCommand, "classify still photos with a model"},
    {"track", sleight::cli::RunTrackCommand,
     "track a hand in a video: letters and 26 pose parameters"},
    {"animate", sleight::cli::RunAnimateCommand,
     "render a track: alone, beside the video or over it"},
    {"export", sleight::cli::RunExportCommand, "export a track as BVH, glTF or CSV"},
    {"bench", sleight::cli::RunBench, "measure speed (bench render, fit, synth, track)"},
};

void PrintUsage(std::FILE* out) {
  std::fprintf(
      out, "usage: sleight COMMAND [options]   (sleight COMMAND --help for options)\n\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-8s %s\n", c.name, c.help);
  std::fprintf(out, "  %-8s %s\n", "version", "print the version");
}

}  // namespace

int main(int argc, char** argv) {
  sleight::ConfigureProcessDefaults();  // before any thread starts
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    PrintUsage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "version") || !std::strcmp(argv[1], "--version")) {
    if (argc > 2) {
      std::fprintf(stderr, "sleight version: error: takes no arguments, got '%s'\n",
                   argv[2]);
      return 2;
    }
    std::printf("sleight %s\n", SLEIGHT_VERSION);
    return 0;
  }
  for (const Command& c : kCommands)
    if (!std::strcmp(argv[1], c.name)) return c.run(argc - 1, argv + 1);
  std::fprintf(stderr, "sleight: error: unknown command '%s' (try sleight --help)\n",
               argv[1]);
  return 2;
}
