#include "eval/letters_check.h"

#include <algorithm>
#include <cstdio>

#include "models/collision.h"
#include "models/inverse_kinematics.h"
#include "models/transitions.h"
#include "render/contact_sheet.h"
#include "render/render_pool.h"
#include "util/error.h"

namespace sleight {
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

// The other entry whose front silhouette overlaps entry i's most, and the IoU.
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

// Limits, the deepest contact, natural order and the tracked reference.
LetterCheck CheckOne(const HandRig& rig, const CollisionChecker& checker,
                     const LibraryPose& entry, const std::string& name,
                     const std::vector<TrackedPose>& tracked) {
  LetterCheck c;
  c.name = name;
  try {
    entry.pose.Check();
  } catch (const OptionError&) {
    c.within_limits = false;
  }
  const Penetration deepest = checker.Deepest(entry.pose);
  c.deepest_mm = 1000 * deepest.depth_m;
  if (deepest.depth_m > 0) c.deepest_finger = FingerName(FingerOfJoint(deepest.joint_a));
  c.deep_collision = checker.IsDeep(deepest);
  const unsigned violations =
      NaturalOrderViolations(checker, entry.pose, &c.natural_order);
  c.disengagement = entry.disengagement;
  c.problem =
      !c.within_limits || c.deep_collision || (violations && entry.disengagement.empty());
  if (violations)
    c.natural_order += entry.disengagement.empty() ? " (NO disengagement)"
                                                   : " -> " + entry.disengagement;
  if (const TrackedPose* t = FindTracked(tracked, "asl " + name, rig.side)) {
    const IkResult cmp = CompareToTracked(rig, entry.pose, t->joints);
    c.tracked = true;
    c.tracked_mean_mm = 1000 * cmp.mean_error_m;
    c.tracked_max_mm = 1000 * cmp.max_error_m;
  }
  return c;
}

}  // namespace

void LettersCheckOptions::Check() const {
  if (rig == nullptr) throw OptionError("rig", "the hand's rig is required");
  if (library == nullptr) throw OptionError("library", "the pose library is required");
  for (const std::string& name : poses)
    if (!library->Has(name))
      throw OptionError("poses", "the library has no entry '" + name + "'");
  if (silhouette_size < 16 || silhouette_size > 2048)
    throw OptionError("silhouette_size", "must be 16..2048");
}

LettersCheckSummary CheckLetters(const LettersCheckOptions& options) {
  options.Check();
  const std::vector<std::string> names =
      options.poses.empty() ? StaticLetters() : options.poses;
  const HandRig& rig = *options.rig;
  const CollisionChecker checker(rig);
  const std::vector<Image8> masks =
      FrontSilhouettes(rig, *options.library, names, options.silhouette_size);
  LettersCheckSummary s;
  for (size_t i = 0; i < names.size(); ++i) {
    LetterCheck c =
        CheckOne(rig, checker, options.library->Get(names[i]), names[i], options.tracked);
    const auto [alike, iou] = MostAlike(masks, i);
    c.most_alike = names[alike];
    c.most_alike_iou = iou;
    s.problems += c.problem;
    s.letters.push_back(std::move(c));
  }
  return s;
}

std::string LettersCheckSummary::Table() const {
  char line[512];
  std::snprintf(line, sizeof line, "%-4s %-7s %-22s %-34s %-13s %s\n", "name", "limits",
                "deepest contact", "natural order", "vs tracked",
                "most alike (front IoU)");
  std::string out = line;
  for (const LetterCheck& c : letters) {
    char contact[64], versus[48] = "-";
    std::snprintf(contact, sizeof contact, "%.1f mm %s%s", std::max(0.0, c.deepest_mm),
                  c.deepest_finger.c_str(), c.deep_collision ? " DEEP" : "");
    if (c.tracked)
      std::snprintf(versus, sizeof versus, "%.0f/%.0f mm", c.tracked_mean_mm,
                    c.tracked_max_mm);
    std::snprintf(line, sizeof line, "%-4s %-7s %-22s %-34s %-13s %s %.2f\n",
                  c.name.c_str(), c.within_limits ? "ok" : "OUTSIDE", contact,
                  c.natural_order.c_str(), versus, c.most_alike.c_str(),
                  c.most_alike_iou);
    out += line;
  }
  std::snprintf(line, sizeof line, "%d problem%s\n", problems, problems == 1 ? "" : "s");
  return out + line;
}

Json LettersCheckSummary::ToJson() const {
  Json rows = Json::array();
  for (const LetterCheck& c : letters) {
    Json tracked_json = nullptr;
    if (c.tracked)
      tracked_json = {{"mean_mm", c.tracked_mean_mm}, {"max_mm", c.tracked_max_mm}};
    rows.push_back({{"name", c.name},
                    {"within_limits", c.within_limits},
                    {"deepest_mm", c.deepest_mm},
                    {"deep_collision", c.deep_collision},
                    {"natural_order", c.natural_order},
                    {"disengagement", c.disengagement},
                    {"vs_tracked", tracked_json},
                    {"most_alike", c.most_alike},
                    {"most_alike_iou", c.most_alike_iou}});
  }
  return {{"letters", rows}, {"problems", problems}};
}

}  // namespace sleight
