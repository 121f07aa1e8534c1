add_executable(sleight main.cc common.cc render_command.cc sheet_command.cc demo_command.cc
                       bench_command.cc letters_command.cc letters_sheet_command.cc
                       letters_check.cc letters_fit_command.cc fit_command.cc
                       eval_command.cc eval_letters_command.cc eval_video_command.cc track_options.cc track_command.cc animate_command.cc synth_command.cc)
target_compile_definitions(sleight PRIVATE SLEIGHT_VERSION="${PROJECT_VERSION}")
target_link_libraries(sleight PRIVATE sleight_eval sleight_anim sleight_track sleight_synth sleight_fit sleight_render sleight_models sleight_util CLI11::CLI11)
if(SLEIGHT_BUILD_BENCH)
  target_link_libraries(sleight PRIVATE sleight_bench)
  target_compile_definitions(sleight PRIVATE SLEIGHT_HAVE_BENCH=1)
endif()
# Option parsing and glue: -O1 (sleight_glue_code); the libraries keep -O3.
sleight_glue_code(sleight)
# The one binary lands at the top of the build folder: build/sleight.
set_target_properties(sleight PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
