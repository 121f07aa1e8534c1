// sleight letters fit: how one person makes the letters, fitted to their
// labelled photos, as forms (alternates) for synth --forms; sleight enroll:
// the user's own, kept in their profile.
#include <cstdio>

#include "cli/commands.h"
#include "cli/common.h"
#include "eval/letter_eval.h"
#include "fit/user_profile.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight::cli {

namespace {

// The photos' options both commands share: whose, which lighting, the
// masks' cache, the fits' picture, threads.
void AddPhotoOptions(CLI::App& app, LetterFormsOptions* o) {
  app.add_option("--person", o->person,
                 "Whose photos (needed if the index holds several)");
  app.add_option("--lighting", o->lighting,
                 "Fit each letter's first photo in this lighting (else its first)")
      ->capture_default_str();
  app.add_option("--cache", o->cache,
                 "Keep each photo's segmentation here for the next run");
  app.add_option("--sheet", o->sheet, "Draw each fit over its photo into this image");
  app.add_option("--threads", o->threads, "Fitting threads (0: one per core)")
      ->capture_default_str();
}

}  // namespace

int RunLettersFit(int argc, char** argv) {
  CLI::App app(
      "Fit each letter's configuration to a person's labelled photos: the letter forms "
      "(LETTER~FORM entries) that synth --forms renders beside the library's.",
      "sleight letters fit");
  RigOptions rig_options;
  rig_options.AddTo(app);
  LetterFormsOptions o;
  std::string out;
  app.add_option("data", o.data,
                 "A folder of labelled photos with index.csv (path, "
                 "class, person, lighting[, rep])")
      ->required();
  app.add_option("--out", out, "The forms: a pose library file")->required();
  app.add_option("--form", o.form,
                 "The forms' name, LETTER~FORM (default: the person's)");
  app.add_option("--profile", o.profile,
                 "The person's profile, for their hand's shape (default: fitted to "
                 "their class 5 photo)");
  AddPhotoOptions(app, &o);
  return RunCommand(app, argc, argv, [&] {
    CheckWritable(out);
    if (!o.sheet.empty()) CheckWritable(o.sheet);
    const HandRig rig = rig_options.Load();
    if (!o.profile.empty()) {
      const Side hand = UserProfile::Read(o.profile).hand;
      if (hand != rig.side)
        throw OptionError("--hand", std::string("the profile is a ") + SideName(hand) +
                                        " hand; give --hand to match it");
    }
    o.rig = &rig;
    const PoseLibrary forms = FitLetterForms(o);
    forms.Write(out);
    std::printf("letters fit: %zu forms written to %s\n", forms.entries().size(),
                out.c_str());
    return 0;
  });
}

int RunEnroll(int argc, char** argv) {
  CLI::App app(
      "Enrol a user's labelled photos of the letters: each letter's configuration fitted "
      "to its photo becomes the user's own form (LETTER~own), kept in a copy of their "
      "profile, which synth renders beside the library's letters.",
      "sleight enroll");
  LetterFormsOptions o;
  o.form = "own";
  std::string out;
  app.add_option("photos", o.data,
                 "A folder of the user's labelled photos with index.csv (path, class, "
                 "person, lighting[, rep])")
      ->required();
  app.add_option("--profile", o.profile, "The user's profile (sleight fit)")->required();
  app.add_option("--out", out, "The enrolled profile folder to write")->required();
  app.add_option("--form", o.form, "The forms' name, LETTER~FORM")->capture_default_str();
  AddPhotoOptions(app, &o);
  return RunCommand(app, argc, argv, [&] {
    CheckWritableFolder(out);
    if (!o.sheet.empty()) CheckWritable(o.sheet);
    UserProfile profile = UserProfile::Read(o.profile);
    const HandRig rig = LoadDefaultRig(profile.hand);
    o.rig = &rig;
    profile.forms = FitLetterForms(o);
    profile.Write(out);
    std::printf("enroll: %zu forms of the user's own kept in %s\n",
                profile.forms.entries().size(), out.c_str());
    return 0;
  });
}

}  // namespace sleight::cli
