# The pose library is the project's own data, compiled in so that the binary
# needs no data path; CMake re-runs when the file changes.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/poses/library.json SLEIGHT_POSE_LIBRARY_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS poses/library.json)
configure_file(pose_library_data.cc.in ${CMAKE_CURRENT_BINARY_DIR}/pose_library_data.cc @ONLY)

sleight_add_library(sleight_models
  SOURCES joints.cc hand_pose.cc hand_shape.cc hand_rig.cc rig_loader.cc kinematics.cc
          basic_poses.cc inverse_kinematics.cc tracked_poses.cc pose_library.cc collision.cc transitions.cc
          ${CMAKE_CURRENT_BINARY_DIR}/pose_library_data.cc
  DEPS sleight_util glm::glm Eigen3::Eigen)
target_link_libraries(sleight_models PRIVATE assimp::assimp)

if(SLEIGHT_BUILD_TESTS)
  sleight_add_test(models joints_test DEPS sleight_models)
  sleight_add_test(models hand_pose_test DEPS sleight_models)
  sleight_add_test(models rig_loader_test DEPS sleight_models assimp::assimp)
  sleight_add_test(models kinematics_test DEPS sleight_models)
  sleight_add_test(models pose_library_test DEPS sleight_models)
  sleight_add_test(models inverse_kinematics_test DEPS sleight_models)
  sleight_add_test(models collision_test DEPS sleight_models)
  sleight_add_test(models transitions_test DEPS sleight_models)
endif()

sleight_add_fuzzer(models pose DEPS sleight_models)
sleight_add_fuzzer(models shape DEPS sleight_models)
sleight_add_fuzzer(models pose_library DEPS sleight_models)
sleight_add_fuzzer(models rig_mapping DEPS sleight_models)
