// Pieces every subcommand shares: rig options, value parsers, error handling.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <utility>
#include <vector>

#include "fit/hand_fitter.h"
#include "models/hand_rig.h"
#include "util/error.h"

namespace sleight::cli {

// --hand, --rig, --rig-mapping.
struct RigOptions {
  std::string hand = "right";
  std::string rig_path;
  std::string mapping_path;
  void AddTo(CLI::App& app,
             bool allow_auto = false);  // allow_auto: --hand auto (the caller handles it)
  HandRig Load() const;
};

// "r,g,b" or "x,y,z" into a vector; OptionError names `option`.
glm::dvec3 ParseVec3(const std::string& text, const std::string& option);

// A library option's field and the flag that sets it, as the options
// structs' Check()s name them (OptionError::field()): {"majority_window",
// "--window"}. A field may be listed with two flags (a deprecated alias
// first): the one given on the command line is named.
using FlagOfField = FieldNames;

// The silhouette fit's flags, shared by `fit` and `eval fit`:
// --resolutions, --restarts, --max-evaluations, --prior-weight, --seed;
// `demo` and `eval video` take them as --fit-resolutions and so on
// (prefix "fit-"; their --seed is the database's). Resolve() parses
// --resolutions into `fit` (OptionError naming it).
struct FitterFlags {
  std::string prefix, resolutions;
  void AddTo(CLI::App& app, FitOptions* fit, const std::string& flag_prefix = "");
  void Resolve(FitOptions* fit) const;
  // FitOptions' fields and their flags, for WithFlags and RunCommand.
  FlagOfField Flags() const;
};

// The flag of `app` that sets `field`: from `flags`, else "--" and the field
// with '-' for '_' if `app` has that flag (familiar_factor: --familiar-factor);
// empty if none does.
std::string FlagOf(const CLI::App& app, const FlagOfField& flags,
                   const std::string& field);

// Parses argv with `app` and runs `body`, turning every failure into one
// line "sleight NAME: error: ..." on stderr, an OptionError's fields named
// by their flags (FlagOf with `flags`). Exit codes: 0 ok, 1 a bad or missing
// file or a failed resource, 2 a bad option.
int RunCommand(CLI::App& app, int argc, char** argv, const FlagOfField& flags,
               const std::function<int()>& body);
int RunCommand(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// Runs `body` (a library's Check() or pipeline), turning an OptionError
// that names a field of `flags` into one naming its flag, for a field that
// means one flag only here (a function's `path`: --gltf). An error with no
// field() is read as text: its leading field ("repeats: ..." or "protocol
// lighting: ...") and one after "with " ("only with letters_from") become
// the flags. Others pass unchanged.
void WithFlags(const FlagOfField& flags, const std::function<void()>& body);

// A seed is a whole number from 0 to 2^64 - 1, written in digits: CLI11
// alone turns -1 and 2^64 into 2^64 - 1.
const CLI::Validator& SeedCheck();

}  // namespace sleight::cli
