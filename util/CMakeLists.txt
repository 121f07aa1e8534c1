sleight_add_library(sleight_util
  SOURCES error.cc image.cc atomic_file.cc json_file.cc image_io.cc progress.cc assets.cc strings.cc
          optimize.cc
  DEPS nlohmann_json::nlohmann_json PkgConfig::OIIO Threads::Threads)
target_link_libraries(sleight_util PRIVATE NLopt::nlopt)
target_compile_definitions(sleight_util PRIVATE SLEIGHT_ASSET_DIR="${SLEIGHT_ASSET_DIR}")

if(SLEIGHT_BUILD_TESTS)
  sleight_add_test(util json_file_test DEPS sleight_util)
  sleight_add_test(util atomic_file_test DEPS sleight_util)
  sleight_add_test(util optimize_test DEPS sleight_util)
  sleight_add_test(util image_io_test DEPS sleight_util)
endif()
