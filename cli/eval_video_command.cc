// sleight eval video: a video tracked (by the demo's pipeline, or a given
// track) against per-frame reference landmarks from another tracker
// (eval/video_eval.h).
#include <cstdio>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/track_options.h"
#include "eval/video_eval.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/json_file.h"

namespace sleight::cli {
namespace {

// --repeats N: every draw's line, their means, the report of them all.
int EvaluateRepeats(const VideoEvalOptions& o, const FlagOfField& flags,
                    const std::string& report) {
  VideoEvalRepeats repeats;
  WithFlags(flags, [&] { repeats = EvaluateVideoRepeats(o); });
  std::printf("%s", repeats.Report().c_str());
  if (!report.empty()) WriteJsonFile(report, repeats.ToJson());
  return 0;
}

// The demo pipeline's options that eval video passes on: the fit of the
// frame, the database, the hand's choice, the networks, the refinement.
void AddPipelineOptions(CLI::App& app, DemoOptions* demo, FitterFlags* fitter) {
  app.add_option("--frame", demo->frame, "The frame the profile is fitted to")
      ->capture_default_str();
  app.add_option("--per-view", demo->per_view,
                 "Database perturbations per letter and view")
      ->capture_default_str();
  app.add_option("--letters", demo->letters,
                 "The database's configurations (default: the demo's video set)");
  app.add_flag("--back", demo->back_views,
               "The database also sees every view from behind (the back of the hand)");
  app.add_flag("--builtin-forms", demo->builtin_forms,
               "The database also renders the built-in letter forms (a third signer's, "
               "models/poses/forms-handy.json), as synth does");
  AddHandChoiceOptions(app, &demo->tracker);
  fitter->AddTo(app, &demo->fit, "fit-");
  AddNetworkOptions(app, &demo->nets);
  app.add_flag("!--no-refine", demo->refine_video,
               "On a video: do not refine each frame's pose against its silhouette "
               "(faster, worse keypoints)");
}

}  // namespace

int RunEvalVideo(int argc, char** argv) {
  CLI::App app(
      "Track a video and judge its 21 keypoints per frame against reference landmarks "
      "(MediaPipe's).",
      "sleight eval video");
  VideoEvalOptions o;
  std::string report;
  app.add_option("video", o.video, "The video")->required();
  app.add_option("--reference", o.reference,
                 "The reference landmarks (reference-landmarks JSON)")
      ->required();
  app.add_option("--track", o.track,
                 "Judge this track (sleight track) instead of tracking the video anew");
  app.add_option("--out", o.out_dir, "Folder for the pipeline's outputs and the pictures")
      ->capture_default_str();
  app.add_option("--report", report, "Write the figures as JSON");
  app.add_option("--pck", o.pck_threshold,
                 "PCK's threshold, in hand sizes (wrist to middle-finger MCP)")
      ->capture_default_str();
  app.add_option("--seed", o.demo.seed, "Seed of the database rendered for the video")
      ->capture_default_str()
      ->check(SeedCheck());
  app.add_option(
         "--repeats", o.repeats,
         "Databases drawn (seeds --seed, --seed + 1, ...), each tracked and judged "
         "in OUT/seed-S; prints each and their mean")
      ->capture_default_str();
  FitterFlags fitter;
  AddPipelineOptions(app, &o.demo, &fitter);
  return RunCommand(app, argc, argv, [&] {
    fitter.Resolve(&o.demo.fit);
    FlagOfField flags = DemoFlags();
    for (const auto& f : fitter.Flags()) flags.push_back(f);
    flags.push_back({"pck_threshold", "--pck"});
    flags.push_back({"repeats", "--repeats"});
    WithFlags(flags, [&] { o.Check(); });
    if (!report.empty()) CheckWritable(report);
    o.demo.log = PrintLine;
    if (o.repeats > 1) return EvaluateRepeats(o, flags, report);
    VideoEvalSummary summary;
    WithFlags(flags, [&] { summary = EvaluateVideo(o); });
    std::printf("%s", summary.Report().c_str());
    std::printf("wrote %s and %s\n", summary.sheet.c_str(), summary.plot.c_str());
    if (!report.empty()) WriteJsonFile(report, summary.ToJson());
    return 0;
  });
}

}  // namespace sleight::cli
