# The exporter of the learned-classifier experiment (README.md here), built
# against an installed Sleight: cmake --install build --prefix P, then
#   cmake -S scripts/experiments/learned -B E -DCMAKE_PREFIX_PATH=P && cmake --build E
cmake_minimum_required(VERSION 3.20)
project(sleight_learned_experiment CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Sleight 0.1 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_executable(export_canonical export_canonical.cc)
target_link_libraries(export_canonical PRIVATE Sleight::sleight ${OpenCV_LIBS})
