// sleight letters: the configuration library (convert, sheet, check, fit).
#include <cstdio>
#include <cstring>

#include "cli/commands.h"
#include "cli/common.h"
#include "models/collision.h"
#include "models/inverse_kinematics.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "models/tracked_poses.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight::cli {
namespace {

// Solves the handy.js recordings of every letter and digit on both hands and
// writes a library of the mean angles: the starting point the built-in
// library was edited from.
int RunConvert(int argc, char** argv) {
  CLI::App app("Convert tracked joint positions (handy.js JSON) to a pose library.",
               "sleight letters convert");
  std::string handy, out;
  app.add_option("--handy", handy, "handy-poses.json (25 WebXR joint positions per pose)")
      ->required();
  app.add_option("--out", out, "The pose library to write")->required();
  return RunCommand(app, argc, argv, [&] {
    CheckWritable(out);
    const std::vector<TrackedPose> tracked = ReadHandyPoses(handy);
    const HandRig right = LoadDefaultRig(Side::kRight),
                  left = LoadDefaultRig(Side::kLeft);
    std::vector<std::pair<std::string, PoseKind>> names;
    for (const std::string& l : StaticLetters()) names.push_back({l, PoseKind::kLetter});
    for (const char* d : {"1", "2", "3", "4", "5"})
      names.push_back({d, PoseKind::kDigit});
    const CollisionChecker checker(right);
    PoseLibrary library;
    for (const auto& [name, kind] : names) {
      const TrackedPose* r = FindTracked(tracked, "asl " + name, Side::kRight);
      const TrackedPose* l = FindTracked(tracked, "asl " + name, Side::kLeft);
      if (!r && !l) {
        std::fprintf(stderr, "letters convert: no recording of 'asl %s'\n", name.c_str());
        continue;
      }
      LibraryPose entry;
      entry.name = name;
      entry.kind = kind;
      std::string notes = "IK from handy.js 'asl " + name + "':";
      int count = 0;
      for (const auto& [pose, rig] : {std::pair{r, &right}, std::pair{l, &left}}) {
        if (!pose) continue;
        const IkResult ik = SolveFingerAngles(*rig, pose->joints);
        for (int d = 0; d < kNumFingerDofs; ++d)
          entry.pose.angles_deg[d] += ik.pose.angles_deg[d];
        char buf[96];
        std::snprintf(buf, sizeof buf, " %s mean %.1f mm, max %.1f mm;",
                      SideName(rig->side), 1000 * ik.mean_error_m, 1000 * ik.max_error_m);
        notes += buf;
        ++count;
      }
      for (double& a : entry.pose.angles_deg) a /= count;
      entry.notes = notes + " angles are the mean of both hands";
      double moved_deg = 0;
      entry.pose = ThumbOutOfDeepCollision(checker, entry.pose, &moved_deg);
      if (moved_deg > 0) {
        char buf[96];
        std::snprintf(buf, sizeof buf,
                      "; the thumb moved out of a deep collision by up to %.1f deg",
                      moved_deg);
        entry.notes += buf;
      }
      library.Set(entry);
      std::printf("%-3s %s\n", name.c_str(), entry.notes.c_str());
    }
    library.Write(out);
    return 0;
  });
}

}  // namespace

int RunLetters(int argc, char** argv) {
  if (argc >= 2 && !std::strcmp(argv[1], "convert"))
    return RunConvert(argc - 1, argv + 1);
  if (argc >= 2 && !std::strcmp(argv[1], "sheet"))
    return RunLettersSheet(argc - 1, argv + 1);
  if (argc >= 2 && !std::strcmp(argv[1], "check"))
    return RunLettersCheck(argc - 1, argv + 1);
  if (argc >= 2 && !std::strcmp(argv[1], "fit")) return RunLettersFit(argc - 1, argv + 1);
  std::fprintf(stderr, "sleight letters: error: expected sheet, check, fit or convert\n");
  return 2;
}

}  // namespace sleight::cli
