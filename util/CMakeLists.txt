sleight_add_library(sleight_util
  SOURCES error.cc image.cc atomic_file.cc json_file.cc image_io.cc progress.cc assets.cc strings.cc tar_writer.cc
          optimize.cc process_defaults.cc
  DEPS nlohmann_json::nlohmann_json PkgConfig::OIIO Threads::Threads)
# libpng's simplified API checks a PNG without printing on stderr (image_io.cc).
target_link_libraries(sleight_util PRIVATE NLopt::nlopt PNG::PNG ${CMAKE_DL_LIBS})
# The asset lookup (assets.cc): the source tree's folder for programs of this
# build tree, share/sleight beside an installed program, the installed one.
file(RELATIVE_PATH sleight_assets_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${SLEIGHT_INSTALL_ASSET_DIR})
target_compile_definitions(sleight_util PRIVATE
  SLEIGHT_ASSET_DIR="${SLEIGHT_ASSET_DIR}" SLEIGHT_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SLEIGHT_INSTALLED_ASSET_DIR="${SLEIGHT_INSTALL_ASSET_DIR}"
  SLEIGHT_ASSETS_FROM_BIN="${sleight_assets_from_bin}")

if(SLEIGHT_BUILD_TESTS)
  sleight_add_tests(util TARGET util_tests
    SOURCES assets_test.cc error_test.cc json_file_test.cc atomic_file_test.cc optimize_test.cc image_io_test.cc progress_test.cc tar_writer_test.cc
    DEPS sleight_util)
  # OpenImageIO 2.4's PNG reader leaks its error message when libpng
  # longjmps out of a truncated file (suppressed in .ci/lsan.supp by its
  # frame, PNGInput::PngReadCallback); the full unwinder lets the suppression
  # see that frame through the uninstrumented libraries.
  set_property(TEST util/image_io_test APPEND PROPERTY ENVIRONMENT
               "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0")
endif()
