# trifuse_add_layer(<layer> [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
#
# Builds src/<layer>/*.cpp into the static library trifuse_<layer>, aliased and exported as
# trifuse::<layer>, with include/ as its public include directory. A layer whose folder holds no
# source yet (a later issue fills it) is an INTERFACE library that carries its dependencies, so
# consumers can already link trifuse::<layer>.
function(trifuse_add_layer layer)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/${layer}/*.cpp")
  set(target trifuse_${layer})
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS} ${ARG_PRIVATE_DEPS})
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer} OUTPUT_NAME trifuse_${layer})
  add_library(trifuse::${layer} ALIAS ${target})
  install(TARGETS ${target} EXPORT trifuseTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# trifuse_add_test_suite(<layer> [NEEDS_CLI] [DEPS ...]): tests/<layer>/*.cpp into one GoogleTest
# program. NEEDS_CLI builds the trifuse command first and passes its path as TRIFUSE_CLI_PATH.
function(trifuse_add_test_suite layer)
  cmake_parse_arguments(ARG "NEEDS_CLI" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/${layer}/*.cpp")
  if(NOT sources)
    return()
  endif()
  set(target trifuse_${layer}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_definitions(${target} PRIVATE TRIFUSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_NEEDS_CLI)
    target_compile_definitions(${target} PRIVATE TRIFUSE_CLI_PATH="$<TARGET_FILE:trifuse_cli>")
    add_dependencies(${target} trifuse_cli)
  endif()
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST
                       WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
                       PROPERTIES LABELS ${layer})
endfunction()
