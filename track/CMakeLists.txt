sleight_add_library(sleight_track
  SOURCES features.cc hand_regions.cc classifier.cc model.cc confusion.cc tracker.cc video.cc augment.cc
          reference_landmarks.cc refine.cc track.cc tracker_stages.cc silhouette_net_common.cc
  DEPS sleight_synth sleight_fit sleight_render sleight_util ${OpenCV_LIBS} Eigen3::Eigen)
target_include_directories(sleight_track PUBLIC ${OpenCV_INCLUDE_DIRS})
# Unity files of three sources each, not one of them all: this library was the build's
# longest step (90 s of CI's 227), with the binary and the tests waiting on it.
set_target_properties(sleight_track PROPERTIES UNITY_BUILD_BATCH_SIZE 3)
target_include_directories(sleight_track PRIVATE ${HNSWLIB_INCLUDE_DIR})
# The silhouette networks: SilhouetteNets (silhouette_net.cc) loads their
# libtorch half, the module libsleight_nets.so, on first use
# (silhouette_net_backend.h), so that only a process that uses networks pays
# libtorch's start-up (about 0.55 s). It is built into lib/sleight/ of the
# build tree and installed into lib/sleight/ of the prefix, where the
# program or library finds it as it finds the assets (util/assets.h).
target_sources(sleight_track PRIVATE silhouette_net.cc)
target_link_libraries(sleight_track PUBLIC ${CMAKE_DL_LIBS})
if(SLEIGHT_WITH_TORCH)
  add_library(sleight_nets MODULE silhouette_net_torch.cc)
  target_link_libraries(sleight_nets PRIVATE torch)
  target_include_directories(sleight_nets PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_features(sleight_nets PRIVATE cxx_std_20)
  set_target_properties(sleight_nets PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/sleight)
  file(RELATIVE_PATH sleight_nets_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
       ${CMAKE_INSTALL_FULL_LIBDIR}/sleight/libsleight_nets.so)
  target_compile_definitions(sleight_track PRIVATE
    SLEIGHT_NETS_MODULE_BUILT="$<TARGET_FILE:sleight_nets>"
    SLEIGHT_NETS_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/sleight/libsleight_nets.so"
    SLEIGHT_NETS_FROM_BIN="${sleight_nets_from_bin}"
    SLEIGHT_BUILD_DIR="${PROJECT_BINARY_DIR}")
  install(TARGETS sleight_nets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sleight)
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
