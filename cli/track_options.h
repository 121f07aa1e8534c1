// The tracker's feature and classifier options, shared by train, eval
// letters and bench: the defaults are the best configuration measured;
// --paper selects the paper's own (grey rings only, the VQPCA tree).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "track/model.h"

namespace sleight::cli {

struct ModelOptions {
  TrainOptions train = Defaults();
  bool paper = false;
  std::string channels;  // empty: the default (or the paper's with --paper)
  void AddTo(CLI::App& app);
  // The options after --paper and --features are applied.
  TrainOptions Resolve() const;
  static TrainOptions Defaults();
  static TrainOptions Paper();
};

}  // namespace sleight::cli
