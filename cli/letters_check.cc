// sleight letters check: per letter, limits, collisions, natural order, the
// distance to the tracked reference and the most similar other letter.
#include <cstdio>
#include <map>

#include "cli/commands.h"
#include "cli/common.h"
#include "models/collision.h"
#include "models/inverse_kinematics.h"
#include "models/pose_library.h"
#include "models/tracked_poses.h"
#include "models/transitions.h"
#include "render/contact_sheet.h"
#include "render/render_pool.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/json_file.h"
#include "util/strings.h"

namespace sleight::cli {
namespace {

std::vector<Image8> FrontSilhouettes(const HandRig& rig, const PoseLibrary& library,
                                     const std::vector<std::string>& names, int size) {
  std::vector<Image8> masks(names.size());
  RenderPool pool(rig, 0);
  pool.Run(
      names.size(),
      [&](size_t i) {
        RenderRequest request;
        request.pose = library.Get(names[i]).pose;
        ViewPlacement view;
        view.target_in_world = HandCentre(rig, {}, request.pose);
        request.camera = MakeCamera(size, size, view);
        request.outputs = kOutputMask;
        return request;
      },
      [&](size_t i, RenderResult& r) { masks[i] = std::move(r.mask); });
  return masks;
}

// The distance to the tracked reference's same letter, as the table's text
// ("-" without one) and as the report's (null without one).
Json VersusTracked(const HandRig& rig, const HandPose& pose,
                   const std::vector<TrackedPose>& tracked, const std::string& name,
                   std::string* versus) {
  *versus = "-";
  const TrackedPose* t = FindTracked(tracked, "asl " + name, rig.side);
  if (t == nullptr) return nullptr;
  const IkResult cmp = CompareToTracked(rig, pose, t->joints);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.0f/%.0f mm", 1000 * cmp.mean_error_m,
                1000 * cmp.max_error_m);
  *versus = buf;
  return {{"mean_mm", 1000 * cmp.mean_error_m}, {"max_mm", 1000 * cmp.max_error_m}};
}

// The other letter whose front silhouette overlaps letter i's most, and the IoU.
std::pair<size_t, double> MostAlike(const std::vector<Image8>& masks, size_t i) {
  size_t alike = i;
  double best = -1;
  for (size_t k = 0; k < masks.size(); ++k) {
    if (k == i) continue;
    const double iou = MaskIoU(masks[i], masks[k]);
    if (iou > best) best = iou, alike = k;
  }
  return {alike, best};
}

// One letter checked: its line of the table printed, its row of the report
// returned; `problem` set if it is outside the limits, deep in a collision
// or out of natural order without a disengagement.
Json CheckLetter(const HandRig& rig, const CollisionChecker& checker,
                 const PoseLibrary& library, const std::vector<std::string>& letters,
                 size_t i, const std::vector<Image8>& masks,
                 const std::vector<TrackedPose>& tracked, bool* problem) {
  const LibraryPose& entry = library.Get(letters[i]);
  bool in_limits = true;
  try {
    entry.pose.Check();
  } catch (const OptionError&) {
    in_limits = false;
  }
  const Penetration deepest = checker.Deepest(entry.pose);
  const bool deep = checker.IsDeep(deepest);
  std::string order;
  const unsigned violations = NaturalOrderViolations(checker, entry.pose, &order);
  const bool missing_disengagement = violations && entry.disengagement.empty();
  *problem = !in_limits || deep || missing_disengagement;
  if (violations)
    order += entry.disengagement.empty() ? " (NO disengagement)"
                                         : " -> " + entry.disengagement;
  std::string versus;
  const Json tracked_json = VersusTracked(rig, entry.pose, tracked, letters[i], &versus);
  const auto [alike, best] = MostAlike(masks, i);
  char contact[64];
  std::snprintf(contact, sizeof contact, "%.1f mm %s%s",
                1000 * std::max(0.0, deepest.depth_m),
                deepest.depth_m > 0 ? FingerName(FingerOfJoint(deepest.joint_a)) : "",
                deep ? " DEEP" : "");
  std::printf("%-4s %-7s %-22s %-34s %-13s %s %.2f\n", letters[i].c_str(),
              in_limits ? "ok" : "OUTSIDE", contact, order.c_str(), versus.c_str(),
              letters[alike].c_str(), best);
  return {{"name", letters[i]},
          {"within_limits", in_limits},
          {"deepest_mm", 1000 * deepest.depth_m},
          {"deep_collision", deep},
          {"natural_order", order},
          {"disengagement", entry.disengagement},
          {"vs_tracked", tracked_json},
          {"most_alike", letters[alike]},
          {"most_alike_iou", best}};
}

}  // namespace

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
    const CollisionChecker checker(rig);
    std::vector<TrackedPose> tracked;
    if (!reference.empty()) tracked = ReadHandyPoses(reference);
    const std::vector<std::string> letters =
        names_arg.empty() ? StaticLetters() : SplitString(names_arg, ',');
    for (const std::string& name : letters)
      if (!library.Has(name))
        throw OptionError("--poses: the library has no entry '" + name + "'");
    const std::vector<Image8> masks = FrontSilhouettes(rig, library, letters, 128);

    std::printf("%-4s %-7s %-22s %-34s %-13s %s\n", "name", "limits", "deepest contact",
                "natural order", "vs tracked", "most alike (front IoU)");
    Json rows = Json::array();
    int problems = 0;
    for (size_t i = 0; i < letters.size(); ++i) {
      bool problem = false;
      rows.push_back(
          CheckLetter(rig, checker, library, letters, i, masks, tracked, &problem));
      problems += problem;
    }
    std::printf("%d problem%s\n", problems, problems == 1 ? "" : "s");
    if (!report.empty())
      WriteJsonFile(report, Json{{"letters", rows}, {"problems", problems}});
    return problems ? 1 : 0;
  });
}

}  // namespace sleight::cli
