// The subcommands of the one `sleight` binary; each parses its options,
// calls the libraries and returns an exit code.
#pragma once

#include <string>
#include <vector>

#include "fit/hand_fitter.h"
#include "fit/texture_projection.h"
#include "fit/user_profile.h"
#include "models/pose_library.h"

namespace sleight::cli {

struct FitProfileOptions {
  const HandRig* rig = nullptr;
  const PoseLibrary* library = nullptr;
  std::string start = "5";  // the configuration to start from
  FitOptions fit;
  TextureOptions texture;
};

struct FitProfileResult {
  UserProfile profile;
  FitResult fit;
  Image8 photo;       // as fitted (scaled down if it was large)
  Image8 photo_mask;  // the segmentation
  std::vector<std::string> warnings;
};

// Photo to profile: segment, fit, project the texture. FileError for an
// unreadable photo or one without a hand.
FitProfileResult FitProfileFromPhoto(const std::string& photo_path, const FitProfileOptions& options,
                                     const FitProgress& progress = nullptr);
int RunFit(int argc, char** argv);

// A row of a photo folder's index.csv (the Massey layout).
struct PhotoIndexRow {
  std::string path;  // joined with the folder
  std::string label, person, lighting;
};
// FileError names index.csv and the line.
std::vector<PhotoIndexRow> ReadPhotoIndex(const std::string& data_dir);
int RunEval(int argc, char** argv);
int RunSynth(int argc, char** argv);

int RunRender(int argc, char** argv);
int RunSheet(int argc, char** argv);
int RunDemo(int argc, char** argv);
int RunBench(int argc, char** argv);
int RunLetters(int argc, char** argv);
int RunLettersSheet(int argc, char** argv);
int RunLettersCheck(int argc, char** argv);

}  // namespace sleight::cli
