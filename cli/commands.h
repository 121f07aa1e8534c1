// The subcommands of the one `sleight` binary; each parses its options,
// calls the libraries and returns an exit code.
#pragma once

#include <string>
#include <vector>

#include "track/tracker.h"

namespace sleight::cli {


int RunFit(int argc, char** argv);

// A row of a photo folder's index.csv (the Massey layout).
struct PhotoIndexRow {
  std::string path;  // joined with the folder
  std::string label, person, lighting;
  std::string rep;  // the repetition, if the index has the column ("" if not)
};
// FileError names index.csv and the line.
std::vector<PhotoIndexRow> ReadPhotoIndex(const std::string& data_dir);
int RunEval(int argc, char** argv);
int RunEvalLettersCommand(int argc, char** argv);
int RunEvalVideo(int argc, char** argv);
int RunSynth(int argc, char** argv);
int RunTrainCommand(int argc, char** argv);
int RunClassifyCommand(int argc, char** argv);
int RunTrackCommand(int argc, char** argv);
int RunAnimateCommand(int argc, char** argv);
int RunExportCommand(int argc, char** argv);

int RunRender(int argc, char** argv);
int RunSheet(int argc, char** argv);
int RunDemo(int argc, char** argv);

// What `sleight demo` runs: with `video`, the profile fitted to its `frame`
// (or to `photo`), a database of open-to-closed configurations, the model,
// the track (out_dir/track.json), the animation and the report; without,
// the same on a rendered photo and a rendered word with known truth.
struct DemoOptions {
  std::string out_dir = "demo-out";
  int threads = 0;
  unsigned seed = 1;
  std::string photo, video, word = "today";
  int frame = 0;
  int per_view = 8;
  std::string letters;  // comma-separated; "" for the default set
  bool back_views = false;  // the database also from behind (SynthOptions::back_views)
  bool sheets = true;   // the renderer's contact sheets too
  // On the user's video, each frame's pose refined against its silhouette
  // (TrackerOptions::refine): chosen on open-close-rotate.mp4 (README).
  bool refine_video = true;
  TrackerOptions tracker;
};
void RunDemoPipeline(DemoOptions options);
int RunBench(int argc, char** argv);
int RunLetters(int argc, char** argv);
int RunLettersSheet(int argc, char** argv);
int RunLettersCheck(int argc, char** argv);

}  // namespace sleight::cli
