// Letter recognition on a folder of labelled photos (the Massey layout,
// eval/photo_index.h) under five protocols: what `sleight eval letters`
// runs. The photos are segmented (fit/skin_segmentation.h) and described
// by the tracker's feature (section 4); a classifier (section 5) is trained
// per fold and scored on the fold's held-out photos:
//   person-cv     within each person, 5 folds stratified by letter;
//   lighting      within each person, one lighting condition left out;
//   cross-person  one person left out;
//   sim2real      per person, a database rendered from a profile fitted to
//                 one of their open-hand photos (section 8), no photo
//                 in training;
//   enrolled      sim2real plus one photo of each letter (and its variants,
//                 track/augment.h), tested on the person's other photos.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "fit/skin_segmentation.h"
#include "models/hand_rig.h"
#include "models/pose_library.h"
#include "synth/generator.h"
#include "track/augment.h"
#include "track/confusion.h"
#include "track/model.h"
#include "util/json_file.h"

namespace sleight {

// How the photos are split into training and test (the five
// protocols): leave-one-person-out folds of photos alone (person-cv), one
// lighting against another (lighting), trained on other people's photos
// (cross-person), trained on renders of a profile fitted to each person
// (sim2real), on their enrolment photos and renders (enrolled), or on other
// people's photos and renders of the person's fitted hand (cross-renders:
// issue #13's "cross-person with renders of the test person's fitted hand
// added").
enum class LetterProtocol {
  kPersonCv,
  kLighting,
  kCrossPerson,
  kSim2Real,
  kEnrolled,
  kCrossRenders
};
// "person-cv", "lighting", "cross-person", "sim2real", "enrolled" or
// "cross-renders";
// OptionError naming `protocol` and the choices otherwise.
LetterProtocol ParseLetterProtocol(const std::string& name);
const char* LetterProtocolName(LetterProtocol protocol);

struct LetterEvalOptions {
  std::string data;  // the folder with index.csv
  LetterProtocol protocol = LetterProtocol::kPersonCv;
  std::string cache;   // each photo's segmentation kept here and reused ("" none)
  int threads = 0;     // feature threads (0: one per core)
  TrainOptions train;  // features and classifier
  SegmentationOptions segmentation;
  BootstrapOptions bootstrap;  // the 95% intervals

  // sim2real and enrolled (the rendered protocols).
  const HandRig* rig = nullptr;  // the hand rendered; required by them
  const PoseLibrary* library =
      nullptr;  // the letters rendered (nullptr: the built-in library)
  SynthOptions synth = Sim2RealSynth();  // the databases' (seed: the first's)
  std::string work;   // where profiles and databases go ("" a temporary folder, removed)
  std::string pairs;  // the photos beside their nearest renders, as a picture ("" none)
  int repeats =
      1;  // databases per person (seeds synth.seed onward); each photo scored on each
  // sim2real: everyone rendered with this person's letters, fitted to their
  // enrolment photos (not tested); with `alternates`, beside the library's.
  std::string letters_from;
  bool alternates = false;
  // The rendered protocols: each person's database also renders everyone
  // else's letter forms (LETTER~OTHER, fitted to the other people's
  // enrolment photos; FitLetterForms), beside the library's letters.
  bool forms_from_others = false;
  // enrolled: the enrolment photos' lighting, their variants, whether the
  // rendered database is in the model too, and whether the person's own
  // letters are fitted to the enrolment photos (measured: does not pay).
  std::string enrol_lighting = "dif";
  // augment.variants -1: the protocol's (PhotoAugment).
  AugmentOptions augment = EnrolmentAugment();
  bool enrol_renders = true, enrol_fit = false;

  // OptionError naming the field: "protocol: ...", "repeats: ...",
  // "augment.variants: ...", "segmentation.FIELD: ...", "bootstrap.resamples: ...".
  // Needs no file; EvaluateLetters checks the index against letters_from.
  void Check() const;
  bool Rendered() const {
    return protocol == LetterProtocol::kSim2Real ||
           protocol == LetterProtocol::kEnrolled ||
           protocol == LetterProtocol::kCrossRenders;
  }
  // A database is rendered and trained on: the rendered protocols, but
  // enrolled without renders (enrol_renders false) trains on photos alone.
  bool TrainsOnRenders() const {
    return Rendered() && (protocol != LetterProtocol::kEnrolled || enrol_renders);
  }
  static SynthOptions Sim2RealSynth();  // 20 perturbations a letter and view
  // The variants of each training photo when augment.variants is -1:
  // kEnrolmentVariants (track/augment.h), but cross-renders' as before
  // session 22.
  static constexpr int kCrossRendersVariants = 100;
  // variants and fill_holes -1: the protocol's (kEnrolmentVariants and
  // kEnrolmentFillHoles for enrolled; cross-renders 100 and none).
  static AugmentOptions EnrolmentAugment();
  // `augment` with its variants and filled holes resolved for the protocol.
  AugmentOptions PhotoAugment() const;
};

struct LetterEvalSummary {
  std::string data, protocol;
  int repeats = 1;
  TrainOptions train;
  std::vector<std::string> letters;  // the 24 static letters, the confusion's order
  ConfusionMatrix confusion{std::vector<std::string>{}};  // every trial
  AccuracyInterval overall;                               // per photo, bootstrapped
  std::map<std::string, AccuracyInterval> per_person;
  long photos = 0;               // tested
  long no_hand = 0;              // of them, without a hand found
  Json folds = Json::array();    // {"fold", "tested", "accuracy"} each
  Json skipped = Json::array();  // {"person", "why"}: people a protocol could not test
  double seconds = 0;
  // "eval letters P: accuracy A (95% interval L-H) over N photos (M without a hand
  // found)[, each on R databases]".
  std::string OneLine() const;
  // OneLine, then per person "  PERSON: A (L-H)" and "  per letter: a 0.97 b ...", a line
  // each.
  std::string Report() const;
  // The report file (format sleight-eval-letters, version 1).
  Json ToJson(const std::string& confusion_image) const;
};

// Runs the evaluation. OptionError naming the field for options the index
// contradicts (a lighting protocol with nobody in two lightings, a
// letters_from nobody); FileError naming a missing or bad index or photo.
// Progress and per-fold notes go to standard error.
LetterEvalSummary EvaluateLetters(const LetterEvalOptions& options);

// Letter forms (issue #13, item 3): how one person makes the letters, as
// alternates of the library's. Each static letter's first photo of the
// person in `lighting` (another lighting where it has none) is fitted from
// the library's letter with their hand's shape (FitConfiguration), and
// becomes the entry LETTER~FORM, labelled LETTER: `synth --forms` renders
// it beside the library's own.
struct LetterFormsOptions {
  std::string data;    // the folder with index.csv
  std::string person;  // whose photos ("": the index's only person)
  std::string form;    // the entries' suffix ("": the person's name)
  std::string lighting = "dif";
  std::string profile;           // their profile ("": fitted to their class 5 photo)
  std::string cache;             // masks kept and reused ("" none)
  std::string sheet;             // the fits drawn here ("" none)
  int threads = 0;               // 0: one per core
  const HandRig* rig = nullptr;  // required
  SegmentationOptions segmentation;
  void Check() const;  // OptionError naming the field
};
// The forms as a library of LETTER~FORM entries. OptionError for a person
// not in the index (or several and none named); FileError naming a bad
// index or photo.
PoseLibrary FitLetterForms(const LetterFormsOptions& options);

// Where `cache_dir` keeps the mask of `photo` (a path inside `data_dir`)
// segmented with `segmentation`: the photo's relative path escaped into one
// file name, masks of another GrabCut size apart.
std::string CachedMaskPath(const std::string& photo, const std::string& data_dir,
                           const std::string& cache_dir,
                           const SegmentationOptions& segmentation);

}  // namespace sleight
