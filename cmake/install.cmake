# cmake --install BUILD [--prefix P]: the static libraries in P/lib, their
# headers in P/include/sleight/FOLDER/, the sleight binary in P/bin, the
# assets in P/share/sleight, the CMake package (find_package(Sleight):
# Sleight::util ... Sleight::eval and Sleight::sleight, all of them) in
# P/lib/cmake/Sleight and P/lib/pkgconfig/sleight.pc. Tests, fuzz targets,
# the test support and the benchmarks are not installed. The package is
# relocatable: tests/install/install_test.sh installs into a temporary
# prefix and builds against it.
include(CMakePackageConfigHelpers)

# In link order: each library before the ones it uses.
set(SLEIGHT_INSTALLED_FOLDERS eval anim track synth fit render models util)
set(SLEIGHT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Sleight)

# The assets the lookup finds beside an installed program (util/assets.h);
# first, so that a checkout without the rig installs nothing.
set(sleight_rig ${SLEIGHT_ASSET_DIR}/rig/left.glb ${SLEIGHT_ASSET_DIR}/rig/right.glb)
foreach(file IN LISTS sleight_rig)
  install(CODE "if(NOT EXISTS \"${file}\")
    message(FATAL_ERROR \"${file}: missing; run scripts/fetch-rig.sh (or ./build.sh) before installing\")
  endif()")
endforeach()
install(FILES ${sleight_rig} DESTINATION ${CMAKE_INSTALL_DATADIR}/sleight/rig)
file(GLOB sleight_asset_licences CONFIGURE_DEPENDS ${SLEIGHT_ASSET_DIR}/LICENSE*)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${sleight_asset_licences}
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sleight)

set(sleight_libraries "")
set(sleight_pc_libs "")
foreach(folder IN LISTS SLEIGHT_INSTALLED_FOLDERS)
  set_target_properties(sleight_${folder} PROPERTIES EXPORT_NAME ${folder})
  list(APPEND sleight_libraries sleight_${folder})
  string(APPEND sleight_pc_libs " -lsleight_${folder}")
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.h)
  list(FILTER headers EXCLUDE REGEX "_(test|fuzz)\\.h$")
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sleight/${folder})
endforeach()

# Sleight::sleight: every library, for programs that want the lot.
add_library(sleight_all INTERFACE)
target_link_libraries(sleight_all INTERFACE ${sleight_libraries})
set_target_properties(sleight_all PROPERTIES EXPORT_NAME sleight)

install(TARGETS ${sleight_libraries} sleight_all EXPORT SleightTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT SleightTargets NAMESPACE Sleight:: DESTINATION ${SLEIGHT_CMAKE_DIR})
configure_package_config_file(cmake/SleightConfig.cmake.in
  ${PROJECT_BINARY_DIR}/SleightConfig.cmake INSTALL_DESTINATION ${SLEIGHT_CMAKE_DIR})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/SleightConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/SleightConfig.cmake ${PROJECT_BINARY_DIR}/SleightConfigVersion.cmake
        DESTINATION ${SLEIGHT_CMAKE_DIR})

# sleight.pc finds its prefix from its own folder (${pcfiledir}), so the
# tree works wherever it is installed or copied.
file(RELATIVE_PATH sleight_pc_prefix ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" sleight_pc_prefix "${sleight_pc_prefix}")
# libtorch is not linked: the networks' module (track/CMakeLists.txt) is
# installed beside the libraries, in lib/sleight, and loaded with dlopen.
configure_file(cmake/sleight.pc.in ${PROJECT_BINARY_DIR}/sleight.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/sleight.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The binary of the normal build (the sanitized one has none).
if(TARGET sleight)
  install(TARGETS sleight RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
