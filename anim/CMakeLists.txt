sleight_add_library(sleight_anim
  SOURCES animate.cc animate_track.cc export.cc report.cc gltf_export.cc
  DEPS sleight_track sleight_render sleight_models sleight_util ${OpenCV_LIBS})
target_include_directories(sleight_anim PUBLIC ${OpenCV_INCLUDE_DIRS})
# assimp also writes the glTF exports (models/ reads rigs with it).
target_link_libraries(sleight_anim PRIVATE assimp::assimp)

if(SLEIGHT_BUILD_TESTS)
  sleight_add_tests(anim TARGET anim_tests SOURCES export_test.cc report_test.cc animate_test.cc DEPS sleight_anim sleight_fit assimp::assimp)
endif()

sleight_add_fuzzer(anim bvh DEPS sleight_anim)
