// sleight demo: the whole pipeline on a built-in default (or the user's own
// photo and video), eval/demo.h: the renderer's contact sheets and the 24
// letters; a profile fitted to a photo of a hand; a training database
// rendered with it; the tracker's model; a spelled word rendered with known
// truth (or the user's video), tracked, animated side by side; and a
// one-page report.
#include <cstdio>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/track_options.h"
#include "eval/demo.h"

namespace sleight::cli {

int RunDemo(int argc, char** argv) {
  CLI::App app(
      "Run the pipeline on its built-in default and write the results to a folder.",
      "sleight demo");
  DemoOptions o;
  app.add_option("--out", o.out_dir, "Folder for the results")->capture_default_str();
  app.add_option("--threads", o.threads, "Render threads (0: one per core)")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of the made-up hand and the database")
      ->capture_default_str()
      ->check(SeedCheck());
  app.add_option("--photo", o.photo,
                 "Your own photo of the open hand (default: a rendered one, or with "
                 "--video its --frame)");
  app.add_option("--frame", o.frame,
                 "With --video and no --photo: the frame to fit the profile to")
      ->capture_default_str();
  app.add_option("--video", o.video,
                 "Your own video to track (instead of a rendered word; no truth then)");
  app.add_option("--word", o.word, "The word the rendered test video spells")
      ->capture_default_str();
  app.add_option("--per-view", o.per_view, "Database perturbations per letter and view")
      ->capture_default_str();
  app.add_option("--letters", o.letters,
                 "The database's configurations: names and sets (letters, motion, "
                 "video); default letters, "
                 "with --video the video set");
  app.add_flag("--back", o.back_views,
               "The database also sees every view from behind (the back of the hand)");
  app.add_flag("--builtin-forms", o.builtin_forms,
               "The database also renders the built-in letter forms (a third signer's, "
               "models/poses/forms-handy.json), as synth does");
  AddHandChoiceOptions(app, &o.tracker);
  FitterFlags fitter;
  fitter.AddTo(app, &o.fit, "fit-");
  AddNetworkOptions(app, &o.nets);
  app.add_flag("!--no-refine", o.refine_video,
               "On a video: do not refine each frame's pose against its silhouette "
               "(faster, worse keypoints)");
  return RunCommand(app, argc, argv, [&] {
    o.log = PrintLine;
    fitter.Resolve(&o.fit);
    FlagOfField flags = DemoFlags();
    for (const auto& f : fitter.Flags()) flags.push_back(f);
    WithFlags(flags, [&] { RunDemoPipeline(o); });
    return 0;
  });
}

}  // namespace sleight::cli
