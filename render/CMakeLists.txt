sleight_add_library(sleight_render
  SOURCES camera.cc camera_json.cc skinning.cc silhouette_raster.cc renderer.cc render_pool.cc contact_sheet.cc landmarks.cc
          cv_image.cc
  DEPS sleight_models sleight_util glm::glm ${OpenCV_LIBS})
target_link_libraries(sleight_render PRIVATE PkgConfig::OSMESA)
# gl_context.cc is the one file that sees OSMesa.
target_sources(sleight_render PRIVATE gl_context.cc)
target_include_directories(sleight_render PRIVATE ${OpenCV_INCLUDE_DIRS})

if(SLEIGHT_BUILD_TESTS)
  sleight_add_tests(render TARGET render_tests
    SOURCES camera_test.cc skinning_test.cc silhouette_raster_test.cc renderer_test.cc contact_sheet_test.cc landmarks_test.cc cv_image_test.cc
    DEPS sleight_render)
endif()
