file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(trifuse_cli ${cli_sources})
set_target_properties(trifuse_cli PROPERTIES OUTPUT_NAME trifuse RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
target_link_libraries(trifuse_cli PRIVATE trifuse::core trifuse::data trifuse::sim trifuse::eval
                      CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
target_compile_options(trifuse_cli PRIVATE -Wall -Wextra)
target_compile_definitions(trifuse_cli PRIVATE
  TRIFUSE_INSTALLED_SCRIPTS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/trifuse/scripts"
  TRIFUSE_SOURCE_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
install(PROGRAMS "${PROJECT_SOURCE_DIR}/scripts/bench_figures.py" DESTINATION ${CMAKE_INSTALL_DATADIR}/trifuse/scripts)
if(TRIFUSE_WITH_TORCH)
  # `trifuse info --model` reads the learned layer's public API (trifuse::learned, via eval).
  target_compile_definitions(trifuse_cli PRIVATE TRIFUSE_HAS_LEARNED=1)
endif()
install(TARGETS trifuse_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
