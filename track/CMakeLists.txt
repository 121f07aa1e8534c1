sleight_add_library(sleight_track
  SOURCES features.cc hand_regions.cc classifier.cc model.cc confusion.cc tracker.cc video.cc
  DEPS sleight_synth sleight_fit sleight_util ${OpenCV_LIBS} Eigen3::Eigen)
target_include_directories(sleight_track PUBLIC ${OpenCV_INCLUDE_DIRS})

if(SLEIGHT_BUILD_TESTS)
  sleight_add_test(track features_test DEPS sleight_track sleight_render sleight_models)
endif()
if(SLEIGHT_BUILD_TESTS)
  sleight_add_test(track classifier_test DEPS sleight_track)
  sleight_add_test(track video_test DEPS sleight_track)
  sleight_add_test(track hand_regions_test DEPS sleight_track sleight_render sleight_models)
  sleight_add_test(track model_test DEPS sleight_track)
  sleight_add_test(track tracker_test DEPS sleight_track sleight_synth sleight_render sleight_models)
endif()

sleight_add_fuzzer(track classifier DEPS sleight_track)
sleight_add_fuzzer(track model DEPS sleight_track)
sleight_add_fuzzer(track track DEPS sleight_track)
sleight_add_fuzzer(track labels DEPS sleight_track)
