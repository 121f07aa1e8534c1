// The tracker's feature and classifier options, shared by train and eval
// letters: the defaults are the best configuration measured;
// --paper selects the paper's own (grey rings only, the VQPCA tree).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "cli/common.h"
#include "models/pose_library.h"
#include "synth/generator.h"
#include "track/model.h"
#include "track/tracker.h"

namespace sleight::cli {

struct ModelOptions {
  TrainOptions train = Defaults();
  bool paper = false;
  std::string channels;  // empty: the default (or the paper's with --paper)
  std::string method = ClassifierMethodName(Defaults().classifier.method);
  void AddTo(CLI::App& app);
  void AddNetworksTo(CLI::App& app);  // --networks, --net-*: AddTo's last part
  // --networks was typed. Without it the default networks are dropped where
  // they cannot train (another method than nearest, photo-only protocols,
  // databases over stream_above); with it those are errors.
  bool NetworksGiven() const { return networks_flag_ && networks_flag_->count() > 0; }
  // Networks on photos alone train kPhotosAloneEpochs and score at
  // kPhotosAloneTemperature unless --net-epochs, --net-temperature say.
  void UsePhotosAloneDefaults(TrainOptions* options) const;
  // The options after --paper and --features are applied.
  TrainOptions Resolve() const;
  // The best configuration measured: the nearest neighbour and, in a build
  // with libtorch, DefaultNetworkCount() silhouette networks beside it.
  static TrainOptions Defaults();
  static TrainOptions Paper();
  static const FlagOfField& Flags();  // the fields whose flags are not their names

 private:
  CLI::Option* networks_flag_ = nullptr;
  CLI::Option* epochs_flag_ = nullptr;
  CLI::Option* temperature_flag_ = nullptr;
};

// What a database is rendered with: the options `synth` and `eval letters
// --protocol sim2real` share (views, perturbations, letters, library).
struct DatabaseOptions {
  SynthOptions synth;
  std::string pitches = "0", letters, library_path;
  std::string forms_path;  // --forms: letter forms (sleight letters fit) rendered too
  explicit DatabaseOptions(int per_view = SynthOptions{}.per_view) {
    synth.per_view = per_view;
  }
  void AddTo(CLI::App& app);
  // The options after --pitches and --letters are parsed and checked
  // (OptionError naming the flag).
  SynthOptions Resolve() const;
  // The built-in library plus --library and --forms; OptionError for a
  // --letters entry it lacks.
  PoseLibrary Library() const;
  static const FlagOfField& Flags();  // the fields whose flags are not their names
};

// --group-sigma ... --scale-jitter: the database's perturbations (synth,
// eval letters; DatabaseOptions::AddTo's last part).
void AddPerturbationOptions(CLI::App& app, PerturbationOptions* perturbation);

// --networks and --net-*: the silhouette networks' options (train, eval
// letters, demo, eval video).
void AddNetworkOptions(CLI::App& app, SilhouetteNetOptions* options);

// Which region of a frame is the hand (TrackerOptions): the face detector,
// the candidates and their weights, and refinement's palm-or-back decision,
// shared by track, demo and eval video.
void AddHandChoiceOptions(CLI::App& app, TrackerOptions* options);

// DemoOptions' fields and their flags (demo, eval video).
const FlagOfField& DemoFlags();

// Prints a pipeline's step (DemoOptions::log) on standard output, a line.
void PrintLine(const std::string& line);

}  // namespace sleight::cli
