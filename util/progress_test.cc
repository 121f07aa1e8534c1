#include "util/progress.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>

namespace sleight {
namespace {

std::string Contents(std::FILE* f) {
  std::rewind(f);
  std::string text;
  char buffer[256];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;)
    text.append(buffer, n);
  return text;
}

// The tests' main turns progress off; these turn it on for themselves.
struct ProgressOn {
  ProgressOn() { Progress::SetEnabled(true); }
  ~ProgressOn() { Progress::SetEnabled(false); }
};

TEST(Progress, WorkThatEndsEarlyIsAllDone) {
  const ProgressOn on;
  // #18 item 10: a fit that converged in 53% of its evaluation budget
  // ended on "53% done".
  std::FILE* out = std::tmpfile();
  {
    Progress bar("fit", 100, out);
    bar.Add(53);
    bar.Finish();
  }
  EXPECT_EQ(Contents(out).rfind("fit: 53/53 (100%)", 0), 0u) << Contents(out);
  std::fclose(out);
}

TEST(Progress, SetCountsFromTheStart) {
  const ProgressOn on;
  // Callbacks that report the work done so far, not since their last call.
  std::FILE* out = std::tmpfile();
  {
    Progress bar("synth", 100, out);
    bar.Set(30);
    bar.Set(70);
    bar.Add(5);
    bar.Finish();
  }
  EXPECT_EQ(Contents(out).rfind("synth: 75/75 (100%)", 0), 0u) << Contents(out);
  std::fclose(out);
}

TEST(Progress, AnErrorIsNotPrecededByADoneLine) {
  const ProgressOn on;
  // #18 item 9: a command that failed at once printed "fit: 0/16000 (0%)
  // done in 0s" before its one error line.
  std::FILE* out = std::tmpfile();
  try {
    Progress bar("fit", 16000, out);
    throw std::runtime_error("the photo is corrupt");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Contents(out), "");
  {
    Progress bar("fit", 16000, out);  // the same without the error: its line
  }
  EXPECT_NE(Contents(out).find("fit: 0/16000 (0%)"), std::string::npos) << Contents(out);
  std::fclose(out);
}

TEST(Progress, ASlowRateKeepsItsDecimals) {
  const ProgressOn on;
  // A network's batches under load came at fewer than one a second and the
  // bar said "0/s". One step in more than 0.15 s is under 10 a second.
  std::FILE* out = std::tmpfile();
  {
    Progress bar("networks", 2, out);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    bar.Add(1);
    bar.Finish();
  }
  const std::string text = Contents(out);
  const size_t per_second = text.find("/s");
  ASSERT_NE(per_second, std::string::npos) << text;
  EXPECT_NE(text.rfind('.', per_second), std::string::npos) << text;
  EXPECT_EQ(text.find(" 0/s"), std::string::npos) << text;
  std::fclose(out);
}

}  // namespace
}  // namespace sleight
