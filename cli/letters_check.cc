// sleight letters check: per letter, limits, collisions, natural order, the
// distance to the tracked reference and the most similar other letter.
#include "eval/letters_check.h"

#include <cstdio>

#include "cli/commands.h"
#include "cli/common.h"
#include "models/pose_library.h"
#include "models/tracked_poses.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/json_file.h"
#include "util/strings.h"

namespace sleight::cli {

int RunLettersCheck(int argc, char** argv) {
  CLI::App app(
      "Check every letter of the library: joint limits, collisions, natural order, "
      "distance to the tracked reference, most similar other letter.",
      "sleight letters check");
  RigOptions rig_options;
  rig_options.AddTo(app);
  std::string library_path, reference, report, names_arg;
  app.add_option("--library", library_path,
                 "A pose library file to add to the built-in one");
  app.add_option("--reference", reference,
                 "handy-poses.json: report the joint distances to it");
  app.add_option("--report", report, "Write the table as JSON");
  app.add_option("--poses", names_arg,
                 "Comma-separated entries to check (default: the 24 letters)");
  return RunCommand(app, argc, argv, [&] {
    if (!report.empty()) CheckWritable(report);
    const PoseLibrary library = LoadPoseLibrary(library_path);
    const HandRig rig = rig_options.Load();
    LettersCheckOptions o;
    o.rig = &rig;
    o.library = &library;
    if (!reference.empty()) o.tracked = ReadHandyPoses(reference);
    if (!names_arg.empty()) o.poses = SplitString(names_arg, ',');
    const LettersCheckSummary s = CheckLetters(o);
    std::printf("%s", s.Table().c_str());
    if (!report.empty()) WriteJsonFile(report, s.ToJson());
    return s.problems ? 1 : 0;
  });
}

}  // namespace sleight::cli
