# trifuse: leader localization for follower underwater vehicles (optical, acoustic, pressure).
cmake_minimum_required(VERSION 3.20)
# C is needed too: PCL's config pulls in VTK, whose MPI target needs MPI::MPI_C.
project(trifuse VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRIFUSE_WITH_TORCH "Build the learned layer (needs LibTorch)" ON)
option(BUILD_TESTING "Build the unit tests" ON)
option(TRIFUSE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TRIFUSE_BUILD_GEOMETRY "Build the geometry layer (Ceres, PCL, OctoMap)" ON)

find_program(TRIFUSE_CCACHE ccache)
if(TRIFUSE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER "${TRIFUSE_CCACHE}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${TRIFUSE_CCACHE}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(TrifuseLayer)
include(Sanitizers)

# --- dependencies (all from Debian) ------------------------------------------
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(TRIFUSE_BUILD_GEOMETRY)
  find_package(Ceres 2 REQUIRED)
  find_package(octomap REQUIRED)
  find_package(PCL 1.12 REQUIRED COMPONENTS common kdtree search filters segmentation features)
endif()
if(TRIFUSE_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()
# Debian's yaml-cpp 0.7 exports `yaml-cpp`, newer ones `yaml-cpp::yaml-cpp`.
if(TARGET yaml-cpp::yaml-cpp)
  set(TRIFUSE_YAML_TARGET yaml-cpp::yaml-cpp)
else()
  set(TRIFUSE_YAML_TARGET yaml-cpp)
endif()

if(TRIFUSE_WITH_TORCH)
  set(TRIFUSE_WITH_TORCH_BOOL true)
else()
  set(TRIFUSE_WITH_TORCH_BOOL false)
endif()
if(TRIFUSE_BUILD_GEOMETRY)
  set(TRIFUSE_BUILD_GEOMETRY_BOOL true)
else()
  set(TRIFUSE_BUILD_GEOMETRY_BOOL false)
endif()
# build_info.hpp names the git revision; it is refreshed at every build (cmake/BuildInfo.cmake).
set(TRIFUSE_BUILD_INFO "${CMAKE_CURRENT_BINARY_DIR}/include/trifuse/core/build_info.hpp")
add_custom_target(trifuse_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${TRIFUSE_BUILD_INFO}
          -DPROJECT_VERSION=${PROJECT_VERSION} -DTRIFUSE_WITH_TORCH_BOOL=${TRIFUSE_WITH_TORCH_BOOL}
          -DTRIFUSE_BUILD_GEOMETRY_BOOL=${TRIFUSE_BUILD_GEOMETRY_BOOL}
          "-DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}"
          -DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${TRIFUSE_BUILD_INFO}
  COMMENT "" VERBATIM)

# --- layers: one library per folder, exported as trifuse::<layer> -------------
# spdlog (private): Estimator::estimate logs an estimator's internal errors at warn.
trifuse_add_layer(core
  PUBLIC_DEPS Eigen3::Eigen opencv_core ${TRIFUSE_YAML_TARGET} Threads::Threads
  PRIVATE_DEPS spdlog::spdlog)
target_include_directories(trifuse_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
add_dependencies(trifuse_core trifuse_build_info)
trifuse_add_layer(data
  PUBLIC_DEPS trifuse::core
  PRIVATE_DEPS opencv_imgcodecs opencv_imgproc)
trifuse_add_layer(sim
  PUBLIC_DEPS trifuse::core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs)
if(TRIFUSE_BUILD_GEOMETRY)
  trifuse_add_layer(geometry
    PUBLIC_DEPS trifuse::core
    PRIVATE_DEPS Ceres::ceres ${OCTOMAP_LIBRARIES} ${PCL_LIBRARIES} opencv_imgproc opencv_calib3d)
  target_include_directories(trifuse_geometry SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
  target_compile_definitions(trifuse_geometry PRIVATE TRIFUSE_OCTOMAP_VERSION="${octomap_VERSION}")
endif()
if(TRIFUSE_WITH_TORCH)
  trifuse_add_layer(learned
    PUBLIC_DEPS trifuse::core
    PRIVATE_DEPS ${TORCH_LIBRARIES} opencv_imgproc nlohmann_json::nlohmann_json spdlog::spdlog)
  # Private headers (LibTorch modules) live beside the sources, as "learned/xxx.hpp".
  target_include_directories(trifuse_learned PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()
# spdlog (private): the kalman strategy logs the persistent-error fraction its fit() measured.
trifuse_add_layer(fusion PUBLIC_DEPS trifuse::core PRIVATE_DEPS spdlog::spdlog)
set(TRIFUSE_EVAL_ESTIMATOR_LAYERS trifuse::fusion)
if(TRIFUSE_BUILD_GEOMETRY)
  list(APPEND TRIFUSE_EVAL_ESTIMATOR_LAYERS trifuse::geometry)
endif()
if(TRIFUSE_WITH_TORCH)
  list(APPEND TRIFUSE_EVAL_ESTIMATOR_LAYERS trifuse::learned)
endif()
trifuse_add_layer(eval
  PUBLIC_DEPS trifuse::core trifuse::data trifuse::sim ${TRIFUSE_EVAL_ESTIMATOR_LAYERS}
  PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog)
target_include_directories(trifuse_eval PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
if(TRIFUSE_BUILD_GEOMETRY)
  target_compile_definitions(trifuse_eval PRIVATE TRIFUSE_HAS_GEOMETRY=1)
endif()
if(TRIFUSE_WITH_TORCH)
  target_compile_definitions(trifuse_eval PRIVATE TRIFUSE_HAS_LEARNED=1)
endif()

# No estimator may see the simulator (docs/simulator.md): fail the build when a file under
# src/geometry, src/learned or src/fusion (or their headers) includes trifuse/sim.
add_custom_target(trifuse_no_sim_in_estimators ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/CheckNoSimInEstimators.cmake
  COMMENT "" VERBATIM)
add_dependencies(trifuse_eval trifuse_no_sim_in_estimators)

add_dependencies(trifuse_data trifuse_build_info)
add_subdirectory(src/cli)
add_dependencies(trifuse_cli trifuse_build_info)

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRIFUSE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
add_subdirectory(fuzz)  # the libFuzzer targets when TRIFUSE_BUILD_FUZZERS; the checkpoint seed generator

# --- install: headers, libraries, the trifuse command, a package config --------
install(DIRECTORY include/trifuse DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/include/trifuse/core/build_info.hpp"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/trifuse/core)
install(DIRECTORY configs DESTINATION ${CMAKE_INSTALL_DATADIR}/trifuse)
install(EXPORT trifuseTargets NAMESPACE trifuse::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trifuse)
configure_package_config_file(cmake/trifuseConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/trifuseConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trifuse)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/trifuseConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/trifuseConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/trifuseConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trifuse)
