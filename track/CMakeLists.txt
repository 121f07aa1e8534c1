sleight_add_library(sleight_track
  SOURCES features.cc hand_regions.cc classifier.cc model.cc confusion.cc tracker.cc video.cc augment.cc
          reference_landmarks.cc refine.cc track.cc tracker_stages.cc silhouette_net_common.cc
  DEPS sleight_synth sleight_fit sleight_render sleight_util ${OpenCV_LIBS} Eigen3::Eigen)
target_include_directories(sleight_track PUBLIC ${OpenCV_INCLUDE_DIRS})
# Unity files of three sources each, not one of them all: this library was the build's
# longest step (90 s of CI's 227), with the binary and the tests waiting on it.
set_target_properties(sleight_track PROPERTIES UNITY_BUILD_BATCH_SIZE 3)
target_include_directories(sleight_track PRIVATE ${HNSWLIB_INCLUDE_DIR})
# The silhouette networks: libtorch's headers in one file of their own (they
# cost about 30 s to parse), or the stand-in that has none.
if(SLEIGHT_WITH_TORCH)
  target_sources(sleight_track PRIVATE silhouette_net.cc)
  set_source_files_properties(silhouette_net.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  target_link_libraries(sleight_track PRIVATE torch)
else()
  target_sources(sleight_track PRIVATE silhouette_net_none.cc)
endif()

if(SLEIGHT_BUILD_TESTS)
  sleight_add_tests(track TARGET track_tests
    SOURCES features_test.cc classifier_test.cc video_test.cc hand_regions_test.cc model_test.cc tracker_test.cc
            confusion_test.cc augment_test.cc reference_landmarks_test.cc refine_test.cc track_test.cc
            tracker_stages_test.cc silhouette_net_test.cc
    DEPS sleight_track sleight_synth sleight_render sleight_models)
endif()

sleight_add_fuzzer(track classifier DEPS sleight_track)
sleight_add_fuzzer(track model DEPS sleight_track)
sleight_add_fuzzer(track track DEPS sleight_track)
sleight_add_fuzzer(track labels DEPS sleight_track)
