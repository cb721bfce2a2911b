# libFuzzer targets, one a file (*_fuzzer.cpp), each with its seed corpus in corpus/<name>/.
# Built into <build>/fuzz/ when TRIFUSE_BUILD_FUZZERS=ON; scripts/fuzz.sh builds and runs them.
# checkpoint_fuzzer and its seed generator (checkpoint_seeds) need the learned layer. The
# generator is a plain program, also in the normal build (`ninja -C build checkpoint_seeds`,
# not built by default).
set(fixture_definitions TRIFUSE_FUZZ_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/data/fixture"
    TRIFUSE_FUZZ_CHECKPOINT_MODEL="${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_model.yaml")
if(TRIFUSE_WITH_TORCH)
  add_executable(checkpoint_seeds EXCLUDE_FROM_ALL checkpoint_seeds.cpp)
  target_link_libraries(checkpoint_seeds PRIVATE trifuse::learned trifuse::core ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json opencv_core)
  target_compile_definitions(checkpoint_seeds PRIVATE ${fixture_definitions})
  set_target_properties(checkpoint_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
endif()
if(NOT TRIFUSE_BUILD_FUZZERS)
  return()
endif()
file(GLOB fuzzers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cpp")
foreach(src ${fuzzers})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "checkpoint_fuzzer" AND NOT TRIFUSE_WITH_TORCH)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE trifuse::data trifuse::sim trifuse::core)
  if(name STREQUAL "checkpoint_fuzzer")
    target_link_libraries(${name} PRIVATE trifuse::learned nlohmann_json::nlohmann_json opencv_core)
  endif()
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE TRIFUSE_FUZZING=1 ${fixture_definitions})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
endforeach()
