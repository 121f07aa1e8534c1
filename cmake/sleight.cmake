# sleight_add_library(NAME SOURCES... DEPS...): one static library per folder.
# With SLEIGHT_FUZZ its code carries libFuzzer's coverage instrumentation.
function(sleight_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  # Installed, the headers are include/sleight/FOLDER/*.h: consumers write
  # <sleight/render/renderer.h>, and the headers' own "util/error.h" resolve
  # through include/sleight.
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sleight>)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  if(SLEIGHT_FUZZ)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# sleight_glue_code(TARGET): code whose speed does not matter (the CLI's
# option parsing, test bodies, fuzz harnesses) is optimised with -O1 in
# Release builds: it compiles in about half the time of -O3, and the
# libraries that do the work keep -O3. The last -O on the command line wins.
function(sleight_glue_code target)
  if(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo|MinSizeRel)$")
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()

# The suites (TEST/TEST_F/TEST_P first arguments) that SOURCE defines, in
# ${out}; a configure error if it defines none or a TEST line is not parsed.
function(sleight_test_suites source out)
  file(STRINGS ${source} lines REGEX "^(TEST|TEST_F|TEST_P|TYPED_TEST)\\(")
  set(suites "")
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "^[A-Z_]+\\(([A-Za-z0-9_]+),")
      message(FATAL_ERROR "${source}: cannot read the suite of '${line}' (keep TEST(Suite, Name) on one line)")
    endif()
    list(APPEND suites ${CMAKE_MATCH_1})
  endforeach()
  list(REMOVE_DUPLICATES suites)
  if(NOT suites)
    message(FATAL_ERROR "${source}: no TEST, TEST_F or TEST_P at the start of a line")
  endif()
  set(${out} ${suites} PARENT_SCOPE)
endfunction()

# sleight_add_tests(FOLDER TARGET T SOURCES a_test.cc ... DEPS ...): the
# GoogleTests beside a folder's code, one binary T for the folder (one link,
# not one per file), linked with the shared test main (fixed seed, data
# paths). Each source file is its own CTest test FOLDER/NAME (a_test.cc:
# FOLDER/a_test) that runs the suites the file defines, so the names, the
# parallelism and a test's labels stay per file. Suite names must be unique
# within the folder.
function(sleight_add_tests folder)
  cmake_parse_arguments(ARG "" "TARGET" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_TARGET} ${ARG_SOURCES})
  target_link_libraries(${ARG_TARGET} PRIVATE ${ARG_DEPS} sleight_test_main)
  sleight_glue_code(${ARG_TARGET})
  set(environment "SLEIGHT_ASSETS=${SLEIGHT_ASSET_DIR};SLEIGHT_SHARED=${PROJECT_SOURCE_DIR}/../shared")
  if(SLEIGHT_BUILD_CLI)
    list(APPEND environment "SLEIGHT_BIN=$<TARGET_FILE:sleight>")
  endif()
  set(seen "")
  foreach(source IN LISTS ARG_SOURCES)
    get_filename_component(name ${source} NAME_WE)
    sleight_test_suites(${CMAKE_CURRENT_SOURCE_DIR}/${source} suites)
    foreach(suite IN LISTS suites)
      if(suite IN_LIST seen)
        message(FATAL_ERROR "${folder}/${source}: suite ${suite} is also defined in another file of ${folder}/")
      endif()
    endforeach()
    list(APPEND seen ${suites})
    list(TRANSFORM suites APPEND ".*")
    list(JOIN suites ":" filter)
    add_test(NAME ${folder}/${name} COMMAND ${ARG_TARGET} --gtest_filter=${filter})
    set_tests_properties(${folder}/${name} PROPERTIES ENVIRONMENT "${environment}")
  endforeach()
endfunction()

# sleight_add_fuzzer(FOLDER NAME DEPS...): the fuzz target FOLDER/NAME_fuzz.cc
# (LLVMFuzzerTestOneInput) with its seed and regression corpus in
# FOLDER/fuzz_corpus/NAME/ and an optional dictionary FOLDER/fuzz_corpus/NAME.dict.
# With SLEIGHT_FUZZ a libFuzzer binary (ASan and UBSan); otherwise the same
# target linked with a main that runs each corpus file once. Either way the
# CTest test FOLDER/NAME_fuzz runs the whole corpus, so that an input that
# once crashed, kept there, fails the suite if the crash comes back.
function(sleight_add_fuzzer folder name)
  if(NOT SLEIGHT_FUZZ AND (NOT SLEIGHT_BUILD_TESTS OR NOT SLEIGHT_FUZZ_REPLAY))
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(target ${folder}_${name}_fuzz)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus/${name})
  set(dict ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus/${name}.dict)
  add_executable(${target} ${name}_fuzz.cc)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  sleight_glue_code(${target})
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
