# End-to-end tests of the sleight binary: one binary, a CTest test per file.
sleight_add_tests(tests TARGET e2e_tests
  SOURCES cli_test.cc letters_test.cc fit_cli_test.cc synth_cli_test.cc track_cli_test.cc
          sequence_cli_test.cc massey_letters_test.cc fuzz_findings_test.cc
  DEPS sleight_anim sleight_track sleight_synth sleight_fit sleight_render sleight_models sleight_util ${OpenCV_LIBS})
target_include_directories(e2e_tests PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(e2e_tests PRIVATE SLEIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(e2e_tests sleight)
# The real-photo evaluation: left out of the sanitized build with the rest
# of this folder, and started first (COST) because it is the longest.
set_tests_properties(tests/massey_letters_test PROPERTIES LABELS slow COST 1000)
set_tests_properties(tests/track_cli_test PROPERTIES COST 500)
set_tests_properties(tests/fit_cli_test PROPERTIES COST 300)
# The hostile run (scripts/hostile_run.py): every command with a table of
# bad inputs, from a demo's output; one error line, nothing left or changed.
find_program(SLEIGHT_PYTHON3 NAMES python3 HINTS /usr/bin REQUIRED)
add_test(NAME scripts/hostile_run COMMAND ${SLEIGHT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/hostile_run.py
         --bin $<TARGET_FILE:sleight>)
set_tests_properties(scripts/hostile_run PROPERTIES COST 400)
# The dataset export read back with Python's json, tarfile and zlib alone.
add_test(NAME tests/dataset_export_test COMMAND ${SLEIGHT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/dataset_export_test.py
         --bin $<TARGET_FILE:sleight>)
set_tests_properties(tests/dataset_export_test PROPERTIES ENVIRONMENT "SLEIGHT_ASSETS=${SLEIGHT_ASSET_DIR}")
# The installed tree (cmake/install.cmake): a program built against it with
# find_package and with pkg-config renders from the installed assets and
# reads a database; the binary without its assets fails in one line.
add_test(NAME tests/install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh "${PROJECT_BINARY_DIR}" "${CMAKE_INSTALL_LIBDIR}"
          "${CMAKE_COMMAND}" "${CMAKE_CXX_COMPILER}" "${CMAKE_GENERATOR}" "${CMAKE_MAKE_PROGRAM}"
          "${SLEIGHT_INSTALL_ASSET_DIR}")
set_tests_properties(tests/install PROPERTIES COST 200)
# The sharded flow run locally (scripts/sharded_flow.sh): 3 synth shards at
# once, the merge, train; the merge against a single-process synth, byte for byte.
add_test(NAME tests/sharded_flow_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sharded_flow_test.sh $<TARGET_FILE:sleight>
          ${PROJECT_SOURCE_DIR}/scripts/sharded_flow.sh)
set_tests_properties(tests/sharded_flow_test PROPERTIES ENVIRONMENT "SLEIGHT_ASSETS=${SLEIGHT_ASSET_DIR}")
