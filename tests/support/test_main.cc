// The shared test main: the program's process settings, a fixed seed for
// every test, progress output off.
#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/support/test_support.h"
#include "util/process_defaults.h"
#include "util/progress.h"

int main(int argc, char** argv) {
  sleight::ConfigureProcessDefaults();  // as the program's main does
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::GTEST_FLAG(random_seed) = int(sleight::testing::kTestSeed % 99999);
  std::srand(sleight::testing::kTestSeed);
  sleight::Progress::SetEnabled(false);
  return RUN_ALL_TESTS();
}
