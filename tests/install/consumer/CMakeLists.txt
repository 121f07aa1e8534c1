# A program outside the project, built against an installed Sleight with
# find_package (tests/install/install_test.sh: CMAKE_PREFIX_PATH=PREFIX).
cmake_minimum_required(VERSION 3.22)
project(sleight_consumer LANGUAGES CXX)

find_package(Sleight 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE Sleight::sleight)
