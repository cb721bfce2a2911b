# libFuzzer targets, one a file (*_fuzzer.cpp), each with its seed corpus in corpus/<name>/.
# Built into <build>/fuzz/ when TRIFUSE_BUILD_FUZZERS=ON; scripts/fuzz.sh builds and runs them.
file(GLOB fuzzers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cpp")
foreach(src ${fuzzers})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE trifuse::data trifuse::sim trifuse::core)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE TRIFUSE_FUZZING=1 TRIFUSE_FUZZ_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/data/fixture")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
endforeach()
