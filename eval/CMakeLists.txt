sleight_add_library(sleight_eval
  SOURCES photo_index.cc photo_training.cc letter_eval.cc track_pipeline.cc fit_pipeline.cc sequence_video.cc letters_check.cc demo.cc video_eval.cc fit_eval.cc
  DEPS sleight_anim sleight_track sleight_synth sleight_fit sleight_render sleight_models sleight_util ${OpenCV_LIBS})
target_include_directories(sleight_eval PUBLIC ${OpenCV_INCLUDE_DIRS})

if(SLEIGHT_BUILD_TESTS)
  sleight_add_tests(eval TARGET eval_tests
    SOURCES photo_index_test.cc letter_eval_test.cc track_pipeline_test.cc fit_pipeline_test.cc
    DEPS sleight_eval)
endif()

sleight_add_fuzzer(eval photo_index DEPS sleight_eval)
