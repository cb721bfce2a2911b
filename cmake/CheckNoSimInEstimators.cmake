# Fails when a source or header of an estimator layer includes the simulator (trifuse/sim/...).
# Run at every build (see CMakeLists.txt): an estimator's model of the physics must be its own.
foreach(layer geometry learned fusion)
  file(GLOB_RECURSE files "${SOURCE_DIR}/src/${layer}/*" "${SOURCE_DIR}/include/trifuse/${layer}/*")
  foreach(f ${files})
    file(STRINGS "${f}" hits REGEX "#[ \t]*include[ \t]*[<\"]trifuse/sim/")
    if(hits)
      message(FATAL_ERROR "${f} includes the simulator (${hits}); estimators must not see trifuse/sim")
    endif()
  endforeach()
endforeach()
