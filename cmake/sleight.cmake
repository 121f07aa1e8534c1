# sleight_add_library(NAME SOURCES... DEPS...): one static library per folder.
function(sleight_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

# sleight_add_test(FOLDER NAME DEPS...): a GoogleTest beside the code, named
# FOLDER/NAME in CTest, linked with the shared test main (fixed seed, data paths).
function(sleight_add_test folder name)
  cmake_parse_arguments(ARG "" "" "DEPS;LABELS" ${ARGN})
  set(target ${folder}_${name})
  add_executable(${target} ${name}.cc)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} sleight_test_main)
  add_test(NAME ${folder}/${name} COMMAND ${target})
  set_tests_properties(${folder}/${name} PROPERTIES
    ENVIRONMENT "SLEIGHT_ASSETS=${SLEIGHT_ASSET_DIR};SLEIGHT_SHARED=${PROJECT_SOURCE_DIR}/../shared;SLEIGHT_BIN=$<TARGET_FILE:sleight>")
  if(ARG_LABELS)
    set_tests_properties(${folder}/${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()
