sleight_add_library(sleight_models
  SOURCES joints.cc hand_pose.cc hand_shape.cc hand_rig.cc rig_loader.cc kinematics.cc
          basic_poses.cc
  DEPS sleight_util glm::glm)
target_link_libraries(sleight_models PRIVATE assimp::assimp)

if(SLEIGHT_BUILD_TESTS)
  sleight_add_test(models joints_test DEPS sleight_models)
  sleight_add_test(models hand_pose_test DEPS sleight_models)
  sleight_add_test(models rig_loader_test DEPS sleight_models assimp::assimp)
  sleight_add_test(models kinematics_test DEPS sleight_models)
endif()
