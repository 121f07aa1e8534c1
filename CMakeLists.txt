cmake_minimum_required(VERSION 3.22)
project(sleight VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries also go into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SLEIGHT_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(SLEIGHT_BUILD_CLI "Build the sleight binary and its end-to-end tests (tests/)" ON)
option(SLEIGHT_BUILD_BENCH "Build the benchmarks behind `sleight bench`" ON)
option(SLEIGHT_UNITY_BUILD "Compile each folder's sources in a few unity files (about half the build time; OFF for quick rebuilds of one file)" ON)
option(SLEIGHT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLEIGHT_FUZZ "Build the fuzz targets with libFuzzer (clang; implies SLEIGHT_SANITIZE)" OFF)
# The Python module (python/): needs pybind11-dev and python3-dev. Off in
# the sanitized build (an ASan module needs the sanitizer runtime preloaded
# into python3).
option(SLEIGHT_BUILD_PYTHON "Build the Python module sleight (python/) and its pytest tests" ON)
option(SLEIGHT_FUZZ_REPLAY "Without SLEIGHT_FUZZ: build the fuzz targets as corpus replays and test them (.ci/run turns this off: its sanitized build replays every corpus)" ON)

if(SLEIGHT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SLEIGHT_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++ cmake ...")
  endif()
  set(SLEIGHT_SANITIZE ON)
endif()
if(SLEIGHT_SANITIZE)
  set(SLEIGHT_BUILD_PYTHON OFF)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_definitions(SLEIGHT_SANITIZED=1)  # testing::kUnderSanitizers
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# A unity build parses the heavy headers (OpenCV, Eigen, nlohmann-json,
# CLI11, GoogleTest) once per batch instead of once per file. File-local
# names must then differ between the files of a folder.
set(CMAKE_UNITY_BUILD ${SLEIGHT_UNITY_BUILD})

find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(assimp CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio objdetect)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
# hnswlib (header-only, no CMake config): the approximate index of track/classifier.
find_path(HNSWLIB_INCLUDE_DIR hnswlib/hnswlib.h REQUIRED)
# libtorch (Debian's libtorch-dev): the silhouette networks of
# track/silhouette_net.h. Left out of the sanitized build (libtorch is not
# built with the sanitizers), and optional: without it there are no networks.
option(SLEIGHT_WITH_TORCH "Build the silhouette networks with libtorch" ON)
if(SLEIGHT_SANITIZE)
  set(SLEIGHT_WITH_TORCH OFF)
endif()
if(SLEIGHT_WITH_TORCH)
  find_package(Torch CONFIG QUIET)
  if(NOT Torch_FOUND)
    message(STATUS "libtorch not found (Debian's libtorch-dev): building without the silhouette networks")
    set(SLEIGHT_WITH_TORCH OFF)
  endif()
endif()

# Where the product looks for its default assets (the rig) when neither
# --rig nor SLEIGHT_ASSETS says otherwise: programs of this build tree in
# the source tree's folder, installed ones in share/sleight of their prefix
# (util/assets.h).
include(GNUInstallDirs)
set(SLEIGHT_ASSET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets" CACHE PATH "Default asset folder")
set(SLEIGHT_INSTALL_ASSET_DIR "${CMAKE_INSTALL_FULL_DATADIR}/sleight")
# OpenCV's frontal face cascade (Debian's opencv-data), which keeps faces out
# of the hand regions; SLEIGHT_FACE_CASCADE in the environment overrides it.
find_file(SLEIGHT_FACE_CASCADE haarcascade_frontalface_default.xml
  PATHS /usr/share/opencv4/haarcascades /usr/local/share/opencv4/haarcascades
  DOC "OpenCV's haarcascade_frontalface_default.xml")
if(NOT SLEIGHT_FACE_CASCADE)
  message(FATAL_ERROR "haarcascade_frontalface_default.xml not found: install Debian's opencv-data (./build.sh does)")
endif()

include(cmake/sleight.cmake)
if(SLEIGHT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests/support)
endif()

add_subdirectory(util)
add_subdirectory(models)
add_subdirectory(render)
add_subdirectory(fit)
add_subdirectory(synth)
add_subdirectory(track)
add_subdirectory(anim)
add_subdirectory(eval)
if(SLEIGHT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# The sanitized build (./build.sh sanitize) leaves out the binary, the
# benchmarks and the end-to-end tests: those run once, in the normal build.
if(SLEIGHT_BUILD_CLI)
  if(SLEIGHT_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
  add_subdirectory(cli)
  if(SLEIGHT_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
endif()
sleight_write_fuzzer_list()
# The programs that train or run silhouette networks have their libtorch
# module built with them (track/CMakeLists.txt). Not the track library
# itself: its objects would then wait for the module's 30 s of libtorch
# headers before compiling.
if(TARGET sleight_nets)
  foreach(program sleight sleight_python track_tests eval_tests anim_tests e2e_tests
                  track_model_fuzz)
    if(TARGET ${program})
      add_dependencies(${program} sleight_nets)
    endif()
  endforeach()
endif()
# cmake --install: the libraries, headers, assets, CMake package and sleight.pc.
include(cmake/install.cmake)
