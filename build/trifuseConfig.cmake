# Package config for trifuse: find_package(trifuse CONFIG) gives trifuse::core, trifuse::data,
# trifuse::sim, trifuse::fusion, trifuse::eval, and trifuse::geometry / trifuse::learned when built.

####### Expanded from @PACKAGE_INIT@ by configure_package_config_file() #######
####### Any changes to this file will be overwritten by the next CMake run ####
####### The input file was trifuseConfig.cmake.in                            ########

get_filename_component(PACKAGE_PREFIX_DIR "${CMAKE_CURRENT_LIST_DIR}/../../../" ABSOLUTE)

macro(set_and_check _var _file)
  set(${_var} "${_file}")
  if(NOT EXISTS "${_file}")
    message(FATAL_ERROR "File or directory ${_file} referenced by variable ${_var} does not exist !")
  endif()
endmacro()

macro(check_required_components _NAME)
  foreach(comp ${${_NAME}_FIND_COMPONENTS})
    if(NOT ${_NAME}_${comp}_FOUND)
      if(${_NAME}_FIND_REQUIRED_${comp})
        set(${_NAME}_FOUND FALSE)
      endif()
    endif()
  endforeach()
endmacro()

####################################################################################

include(CMakeFindDependencyMacro)
find_dependency(Threads)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(OpenCV 4 COMPONENTS core imgproc imgcodecs)
find_dependency(yaml-cpp)
find_dependency(nlohmann_json 3)
set(trifuse_WITH_TORCH ON)
set(trifuse_WITH_GEOMETRY ON)
if(trifuse_WITH_GEOMETRY)
  find_dependency(Ceres 2)
  find_dependency(octomap)
  find_dependency(PCL 1.12 COMPONENTS common kdtree)
endif()
if(trifuse_WITH_TORCH)
  find_dependency(Torch)
endif()

include("${CMAKE_CURRENT_LIST_DIR}/trifuseTargets.cmake")
check_required_components(trifuse)
