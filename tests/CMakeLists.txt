find_package(GTest REQUIRED)
include(GoogleTest)

trifuse_add_test_suite(core DEPS trifuse::core)
# The data tests replay the fuzz targets' findings (fuzz/fuzz_targets.hpp), which read sim configs too.
trifuse_add_test_suite(data NEEDS_CLI DEPS trifuse::data trifuse::sim trifuse::core opencv_imgcodecs)
if(TARGET trifuse_data_tests)
  target_include_directories(trifuse_data_tests PRIVATE "${PROJECT_SOURCE_DIR}")
endif()
trifuse_add_test_suite(sim NEEDS_CLI DEPS trifuse::eval trifuse::sim trifuse::data trifuse::core opencv_imgproc opencv_imgcodecs)
if(TRIFUSE_BUILD_GEOMETRY)
  # Geometry tests may include the layer's private headers (cost functors) from src/.
  trifuse_add_test_suite(geometry DEPS trifuse::geometry trifuse::eval trifuse::data trifuse::core
                         Ceres::ceres ${OCTOMAP_LIBRARIES} ${PCL_LIBRARIES} opencv_imgproc opencv_imgcodecs opencv_calib3d)
  if(TARGET trifuse_geometry_tests)
    target_include_directories(trifuse_geometry_tests PRIVATE "${PROJECT_SOURCE_DIR}/src" ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
  endif()
endif()
trifuse_add_test_suite(fusion DEPS trifuse::fusion trifuse::core)
if(TARGET trifuse_fusion_tests)
  # Fusion tests may include the layer's private headers (persistent_error.hpp) from src/.
  target_include_directories(trifuse_fusion_tests PRIVATE "${PROJECT_SOURCE_DIR}/src")
endif()
if(TRIFUSE_WITH_TORCH)
  # Learned tests may include the layer's private headers (LibTorch modules) from src/.
  trifuse_add_test_suite(learned NEEDS_CLI DEPS trifuse::learned trifuse::eval trifuse::core
                         ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json opencv_imgproc)
  if(TARGET trifuse_learned_tests)
    # ... and replay the checkpoint fuzz target (fuzz/checkpoint_fuzz.hpp) from the source root.
    target_include_directories(trifuse_learned_tests PRIVATE "${PROJECT_SOURCE_DIR}/src" "${PROJECT_SOURCE_DIR}")
  endif()
endif()
trifuse_add_test_suite(eval NEEDS_CLI DEPS trifuse::eval trifuse::sim trifuse::data trifuse::core nlohmann_json::nlohmann_json opencv_imgcodecs)
if(TARGET trifuse_eval_tests)
  target_include_directories(trifuse_eval_tests PRIVATE "${PROJECT_SOURCE_DIR}/src")
  if(TRIFUSE_BUILD_GEOMETRY)
    target_compile_definitions(trifuse_eval_tests PRIVATE TRIFUSE_HAS_GEOMETRY=1)
  endif()
endif()

# Installs the project into a temporary prefix and builds examples/consumer against it.
add_test(NAME install.consumer_builds_against_installed_package
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/install-test
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DTRIFUSE_WITH_TORCH=${TRIFUSE_WITH_TORCH}
                 -DTRIFUSE_BUILD_GEOMETRY=${TRIFUSE_BUILD_GEOMETRY}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.cmake)
set_tests_properties(install.consumer_builds_against_installed_package PROPERTIES LABELS install TIMEOUT 900)
