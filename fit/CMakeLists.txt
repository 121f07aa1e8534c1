sleight_add_library(sleight_fit
  SOURCES skin_segmentation.cc hand_fitter.cc texture_projection.cc user_profile.cc synthetic_photo.cc
          photo_fit.cc forearm.cc face_detector.cc
  DEPS sleight_render sleight_models sleight_util ${OpenCV_LIBS})
target_include_directories(sleight_fit PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(sleight_fit PRIVATE SLEIGHT_FACE_CASCADE="${SLEIGHT_FACE_CASCADE}")

if(SLEIGHT_BUILD_TESTS)
  sleight_add_tests(fit TARGET fit_tests
    SOURCES skin_segmentation_test.cc hand_fitter_test.cc forearm_test.cc face_detector_test.cc
    DEPS sleight_fit sleight_render sleight_models)
endif()

sleight_add_fuzzer(fit profile DEPS sleight_fit)
