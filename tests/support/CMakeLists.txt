add_library(sleight_test_main STATIC test_main.cc test_support.cc)
target_include_directories(sleight_test_main PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sleight_test_main PUBLIC GTest::gtest sleight_util)

# The main of fuzz targets in builds without libFuzzer (sleight_add_fuzzer).
add_library(sleight_fuzz_replay STATIC fuzz_replay_main.cc)
target_include_directories(sleight_fuzz_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sleight_fuzz_replay PUBLIC sleight_util)
