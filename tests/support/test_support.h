// Shared by every test: the fixed seed, temporary folders, the data folders.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace sleight::testing {

// The one seed every test's randomness starts from (COLMAP's gtest_main habit).
constexpr uint32_t kTestSeed = 20261212;

// Whether this build runs under AddressSanitizer and UBSan (./build.sh
// sanitize). Tests that repeat one code path on many inputs (three fits
// where one exercises every line) take fewer there: the sanitizers look
// for memory and UB errors on the paths, and the normal build checks the
// figures on all the inputs.
#ifdef SLEIGHT_SANITIZED
constexpr bool kUnderSanitizers = true;
#else
constexpr bool kUnderSanitizers = false;
#endif

// A fresh empty folder under the system's temp dir, removed at exit.
std::string TempDir(const std::string& tag);

// ../shared/data (SLEIGHT_SHARED/data); empty if it is not there.
std::string SharedDataDir();

// The sleight binary built alongside the tests (SLEIGHT_BIN).
std::string SleightBinary();

// Runs a shell command; returns its exit code and fills stdout+stderr.
int RunCommand(const std::string& command, std::string* output);

// The sleight binary run with `args`: exit code and everything it printed.
struct Outcome {
  int exit_code;
  std::string output;
};
Outcome Sleight(const std::string& args);

// The message of the exception `f` throws, or "" if it throws none.
std::string ErrorOf(const std::function<void()>& f);

}  // namespace sleight::testing
