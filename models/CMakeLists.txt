# The pose library is the project's own data, compiled in so that the binary
# needs no data path; CMake re-runs when the file changes.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/poses/library.json SLEIGHT_POSE_LIBRARY_JSON)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/poses/forms-handy.json SLEIGHT_LETTER_FORMS_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS poses/library.json
                                                             poses/forms-handy.json)
configure_file(pose_library_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/pose_library_data.cc @ONLY)

sleight_add_library(sleight_models
  SOURCES joints.cc hand_pose.cc hand_shape.cc hand_rig.cc rig_loader.cc kinematics.cc
          basic_poses.cc inverse_kinematics.cc tracked_poses.cc pose_library.cc collision.cc transitions.cc
          ${CMAKE_CURRENT_BINARY_DIR}/pose_library_data.cc
  DEPS sleight_util glm::glm Eigen3::Eigen)
target_link_libraries(sleight_models PRIVATE assimp::assimp)

if(SLEIGHT_BUILD_TESTS)
  sleight_add_tests(models TARGET models_tests
    SOURCES joints_test.cc hand_pose_test.cc rig_loader_test.cc kinematics_test.cc pose_library_test.cc
            inverse_kinematics_test.cc collision_test.cc transitions_test.cc
    DEPS sleight_models assimp::assimp)
endif()

sleight_add_fuzzer(models pose DEPS sleight_models)
sleight_add_fuzzer(models shape DEPS sleight_models)
sleight_add_fuzzer(models pose_library DEPS sleight_models)
sleight_add_fuzzer(models rig_mapping DEPS sleight_models)
