# sleight_add_library(NAME SOURCES... DEPS...): one static library per folder.
# With SLEIGHT_FUZZ its code carries libFuzzer's coverage instrumentation.
function(sleight_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  if(SLEIGHT_FUZZ)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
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

# sleight_add_fuzzer(FOLDER NAME DEPS...): the fuzz target FOLDER/NAME_fuzz.cc
# (LLVMFuzzerTestOneInput) with its seed and regression corpus in
# FOLDER/fuzz_corpus/NAME/ and an optional dictionary FOLDER/fuzz_corpus/NAME.dict.
# With SLEIGHT_FUZZ a libFuzzer binary (ASan and UBSan); otherwise the same
# target linked with a main that runs each corpus file once. Either way the
# CTest test FOLDER/NAME_fuzz runs the whole corpus, so that an input that
# once crashed, kept there, fails the suite if the crash comes back.
function(sleight_add_fuzzer folder name)
  if(NOT SLEIGHT_FUZZ AND NOT SLEIGHT_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(target ${folder}_${name}_fuzz)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus/${name})
  set(dict ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus/${name}.dict)
  add_executable(${target} ${name}_fuzz.cc)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  if(SLEIGHT_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    # -runs=0: execute every corpus file, mutate nothing, write nothing.
    add_test(NAME ${folder}/${name}_fuzz COMMAND ${target} -runs=0 -timeout=10 -rss_limit_mb=2048 ${corpus})
    if(NOT EXISTS ${dict})
      set(dict "")
    endif()
    set_property(GLOBAL APPEND PROPERTY SLEIGHT_FUZZERS "${folder}/${name}\t$<TARGET_FILE:${target}>\t${corpus}\t${dict}")
  else()
    target_link_libraries(${target} PRIVATE sleight_fuzz_replay)
    add_test(NAME ${folder}/${name}_fuzz COMMAND ${target} ${corpus})
  endif()
  set_tests_properties(${folder}/${name}_fuzz PROPERTIES LABELS fuzz
    ENVIRONMENT "SLEIGHT_ASSETS=${SLEIGHT_ASSET_DIR}")
endfunction()

# With SLEIGHT_FUZZ, BUILD/fuzzers.txt lists every fuzz target for
# `./build.sh fuzz`: name, binary, corpus and dictionary, tab-separated.
function(sleight_write_fuzzer_list)
  if(NOT SLEIGHT_FUZZ)
    return()
  endif()
  get_property(fuzzers GLOBAL PROPERTY SLEIGHT_FUZZERS)
  list(JOIN fuzzers "\n" text)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/fuzzers.txt CONTENT "${text}\n")
endfunction()
