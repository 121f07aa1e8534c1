add_library(sleight_test_main STATIC test_main.cc test_support.cc)
target_include_directories(sleight_test_main PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sleight_test_main PUBLIC GTest::gtest sleight_util)
