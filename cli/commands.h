// The subcommands of the one `sleight` binary; each parses its options,
// calls the libraries and returns an exit code.
#pragma once

namespace sleight::cli {

int RunFit(int argc, char** argv);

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

int RunBench(int argc, char** argv);
int RunLetters(int argc, char** argv);
int RunLettersSheet(int argc, char** argv);
int RunLettersCheck(int argc, char** argv);
int RunLettersFit(int argc, char** argv);
int RunEnroll(int argc, char** argv);

}  // namespace sleight::cli
