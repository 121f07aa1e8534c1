// sleight eval letters: letter recognition on a folder of labelled photos
// (the Massey layout), under the five protocols (eval/letter_eval.h).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/track_options.h"
#include "eval/letter_eval.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/json_file.h"
#include "util/strings.h"

namespace sleight::cli {
namespace fs = std::filesystem;
namespace {

// LetterEvalOptions' fields and their flags.
const FlagOfField& EvalLettersFlags() {
  static const FlagOfField flags{{"protocol", "--protocol"},
                                 {"data", "--data"},
                                 {"threads", "--threads"},
                                 {"pairs", "--pairs"},
                                 {"alternates", "--alternates"},
                                 {"repeats", "--repeats"},
                                 {"letters_from", "--letters-from"},
                                 {"forms_from_others", "--forms-from-others"},
                                 {"enrol_lighting", "--enrol-lighting"},
                                 {"augment.variants", "--enrol-variants"},
                                 {"augment.gradient", "--enrol-gradient"},
                                 {"augment.fill_holes", "--enrol-fill-holes"},
                                 {"segmentation.grabcut_hand_side_px", "--grabcut-side"},
                                 {"bootstrap.resamples", "--bootstrap"},
                                 {"synth.letters", "--letters"},
                                 {"rig", "--rig"}};
  return flags;
}

// eval letters' options, as typed.
struct EvalLettersArgs {
  LetterEvalOptions options;
  std::string report, confusion;
  ModelOptions model;
  RigOptions rig;
  DatabaseOptions database{
      /*per_view=*/LetterEvalOptions::Sim2RealSynth().per_view};  // sim2real's
  std::string protocol = LetterProtocolName(LetterEvalOptions{}.protocol);
};

// The data, protocol, outputs and the protocols' own options.
void AddProtocolOptions(CLI::App& app, EvalLettersArgs* a) {
  LetterEvalOptions& options = a->options;
  app.add_option("--data", options.data, "Folder with index.csv")->required();
  app.add_option("--protocol", a->protocol,
                 "person-cv, lighting, cross-person, sim2real, enrolled or cross-renders "
                 "(other people's photos and renders of the tested person's hand)")
      ->capture_default_str();
  app.add_option("--report", a->report,
                 "Write the figures as JSON (and the confusion picture beside it)");
  app.add_option("--confusion", a->confusion, "Write the confusion matrix picture here");
  app.add_option("--cache", options.cache,
                 "Keep each photo's segmentation here and reuse it next time");
  app.add_option("--threads", options.threads, "Feature threads (0: one per core)")
      ->capture_default_str();
  app.add_option("--work", options.work,
                 "sim2real, enrolled: where profiles and databases go (default: a "
                 "temporary folder)");
  app.add_option(
      "--pairs", options.pairs,
      "sim2real, enrolled: write each letter's photos beside their nearest matches here");
  app.add_option("--enrol-lighting", options.enrol_lighting,
                 "enrolled: the lighting condition the enrolment photos come from")
      ->capture_default_str();
  app.add_option("--enrol-variants", options.augment.variants,
                 "enrolled, cross-renders: variants of each training photo in the model "
                 "(default: 400 enrolled, 100 cross-renders)");
  app.add_option("--enrol-fill-holes", options.augment.fill_holes,
                 "enrolled, cross-renders: the fraction of variants whose mask has its "
                 "holes filled (default: 0.5 enrolled, 0 cross-renders)");
  app.add_option("--enrol-gradient", options.augment.gradient,
                 "enrolled: the variants' light gradient across the hand")
      ->capture_default_str();
  app.add_option("--enrol-renders", options.enrol_renders,
                 "enrolled: the rendered database in the model too")
      ->capture_default_str();
  app.add_option(
         "--enrol-fit", options.enrol_fit,
         "enrolled: render the person's own letters, fitted to the enrolment photos")
      ->capture_default_str();
  app.add_flag(
      "--alternates", options.alternates,
      "sim2real --letters-from: the fitted letters beside the library's, not instead");
  app.add_option("--repeats", options.repeats,
                 "sim2real, enrolled: databases per person (seeds --seed onward); each "
                 "photo scored on each")
      ->capture_default_str();
  app.add_flag("--forms-from-others", options.forms_from_others,
               "sim2real, enrolled, cross-renders: render each person's database also "
               "with everyone else's letter forms (their letters fitted to their "
               "enrolment photos), beside the library's");
  app.add_option("--letters-from", options.letters_from,
                 "sim2real: render everyone with this person's letters, fitted to their "
                 "enrolment photos (not tested)");
}

// The photos' segmentation and the bootstrap.
void AddScoringOptions(CLI::App& app, EvalLettersArgs* a) {
  LetterEvalOptions& options = a->options;
  app.add_option("--grabcut-side", options.segmentation.grabcut_hand_side_px,
                 "Segment the photos with GrabCut at most this many pixels on a side (0: "
                 "full size)")
      ->capture_default_str();
  app.add_option("--bootstrap", options.bootstrap.resamples,
                 "Resamplings of the photos for the 95% intervals")
      ->capture_default_str();
  app.add_option("--bootstrap-seed", options.bootstrap.seed, "The resampling's seed")
      ->capture_default_str()
      ->check(SeedCheck());
}

int EvalLetters(EvalLettersArgs& a) {
  LetterEvalOptions& options = a.options;
  options.train = a.model.Resolve();
  options.synth = a.database.Resolve();
  const PoseLibrary library = a.database.Library();
  options.library = &library;
  options.protocol = ParseLetterProtocol(a.protocol);
  // The default networks train on rendered databases only; networks asked
  // for on photos alone train kPhotosAloneEpochs at kPhotosAloneTemperature
  // unless told.
  if (!options.TrainsOnRenders()) {
    if (!a.model.NetworksGiven()) options.train.nets.networks = 0;
    a.model.UsePhotosAloneDefaults(&options.train);
  } else if (const std::string too =
                 NoDefaultNetworksReason(options.train, options.synth.total_samples());
             !a.model.NetworksGiven() && options.train.nets.networks > 0 &&
             !too.empty()) {
    options.train.nets.networks = 0;
    std::fprintf(stderr, "eval letters: no silhouette networks: a database of %s\n",
                 too.c_str());
  }
  HandRig rig;
  if (options.Rendered()) {
    rig = a.rig.Load();
    options.rig = &rig;
  }
  WithFlags(EvalLettersFlags(), [&] { options.Check(); });
  std::string& confusion = a.confusion;
  if (confusion.empty() && !a.report.empty())
    confusion = fs::path(a.report).replace_extension("").string() + "-confusion.png";
  if (!a.report.empty()) CheckWritable(a.report);
  if (!confusion.empty()) CheckImageOutput(confusion);
  if (!options.pairs.empty()) CheckImageOutput(options.pairs);
  LetterEvalSummary summary;
  WithFlags(EvalLettersFlags(), [&] { summary = EvaluateLetters(options); });
  std::printf("%s", summary.Report().c_str());
  if (!confusion.empty())
    WriteImage(confusion,
               summary.confusion.Draw(
                   "eval letters " + a.protocol + ": accuracy " +
                   FormatNumber(std::round(summary.overall.accuracy * 1000) / 1000)));
  if (!a.report.empty()) WriteJsonFile(a.report, summary.ToJson(confusion));
  return 0;
}

int RunEvalLetters(int argc, char** argv) {
  CLI::App app(
      "Letter recognition on a folder of labelled photos (index.csv of path, class, "
      "person, lighting).",
      "sleight eval letters");
  EvalLettersArgs a;
  a.model.AddTo(app);
  a.rig.AddTo(app);
  AddProtocolOptions(app, &a);
  a.database.AddTo(app);
  AddScoringOptions(app, &a);
  FlagOfField flags = ModelOptions::Flags();
  flags.insert(flags.end(), DatabaseOptions::Flags().begin(),
               DatabaseOptions::Flags().end());
  return RunCommand(app, argc, argv, flags, [&] { return EvalLetters(a); });
}

}  // namespace

int RunEvalLettersCommand(int argc, char** argv) { return RunEvalLetters(argc, argv); }

}  // namespace sleight::cli
