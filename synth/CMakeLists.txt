find_package(ZLIB REQUIRED)
sleight_add_library(sleight_synth
  SOURCES perturbation.cc database.cc generator.cc sequence.cc dataset_export.cc
  DEPS sleight_fit sleight_render sleight_models sleight_util ${OpenCV_LIBS})
target_link_libraries(sleight_synth PRIVATE ZLIB::ZLIB)
target_include_directories(sleight_synth PUBLIC ${OpenCV_INCLUDE_DIRS})

if(SLEIGHT_BUILD_TESTS)
  sleight_add_tests(synth TARGET synth_tests
    SOURCES database_test.cc generator_test.cc sequence_test.cc dataset_export_test.cc
    DEPS sleight_synth)
endif()

sleight_add_fuzzer(synth manifest DEPS sleight_synth)
sleight_add_fuzzer(synth shard DEPS sleight_synth)
sleight_add_fuzzer(synth chunk DEPS sleight_synth)
sleight_add_fuzzer(synth sequence DEPS sleight_synth)
