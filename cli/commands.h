// The subcommands of the one `sleight` binary; each parses its options,
// calls the libraries and returns an exit code.
#pragma once

namespace sleight::cli {

int RunRender(int argc, char** argv);
int RunSheet(int argc, char** argv);
int RunDemo(int argc, char** argv);
int RunBench(int argc, char** argv);
int RunLetters(int argc, char** argv);
int RunLettersSheet(int argc, char** argv);
int RunLettersCheck(int argc, char** argv);

}  // namespace sleight::cli
