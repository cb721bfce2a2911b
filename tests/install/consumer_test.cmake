# Installs trifuse from BUILD_DIR into a temporary prefix, then configures, builds and runs
# examples/consumer and examples/embed_estimator against that prefix with find_package(trifuse
# CONFIG), the latter also on an estimator the installed `trifuse fit` saved.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(f lib/cmake/trifuse/trifuseConfig.cmake lib/cmake/trifuse/trifuseConfigVersion.cmake
          lib/cmake/trifuse/trifuseTargets.cmake include/trifuse/core/sensor_rig.hpp
          include/trifuse/core/build_info.hpp bin/trifuse share/trifuse/configs/rigs/paper.yaml)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "installed tree lacks ${f}")
  endif()
endforeach()
run("configure consumer" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${WORK_DIR}/consumer"
    -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
file(READ "${WORK_DIR}/consumer/CMakeCache.txt" cache)
string(FIND "${cache}" "trifuse_DIR:PATH=${prefix}/lib/cmake/trifuse" found)
if(found EQUAL -1)
  message(FATAL_ERROR "consumer did not find trifuse in the temporary prefix")
endif()
run("build consumer" ${CMAKE_COMMAND} --build "${WORK_DIR}/consumer")
run("run consumer" "${WORK_DIR}/consumer/consumer" "${prefix}/share/trifuse/configs/rigs/paper.yaml")
message(STATUS "${last_output}")
if(NOT last_output MATCHES "4 rangers, 9 ports; ranger a1 hits the leader")
  message(FATAL_ERROR "unexpected consumer output: ${last_output}")
endif()

# examples/embed_estimator: builds the estimator of its config from the installed registry and
# streams a small dataset simulated with the installed trifuse command.
run("configure embed_estimator" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/embed_estimator" -B "${WORK_DIR}/embed"
    -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run("build embed_estimator" ${CMAKE_COMMAND} --build "${WORK_DIR}/embed")
if(DEFINED TRIFUSE_BUILD_GEOMETRY AND NOT TRIFUSE_BUILD_GEOMETRY)
  # Its estimators (stereo, acoustic) are the geometry layer's, which this build leaves out.
  message(STATUS "embed_estimator built; not run: the build has no geometry layer")
  return()
endif()
file(WRITE "${WORK_DIR}/small.yaml" "seed: 5\nvariant: paper\ncases:\n  grid_x_m: [1.0]\n  grid_y_m: [0.9, 1.9]\n  directions: [S]\ntimeline:\n  frames_per_case: 4\n")
run("simulate" "${prefix}/bin/trifuse" -q simulate "${WORK_DIR}/small.yaml" --out "${WORK_DIR}/data")
run("run embed_estimator" "${WORK_DIR}/embed/embed_estimator" "${SOURCE_DIR}/examples/embed_estimator/estimator.yaml" "${WORK_DIR}/data")
message(STATUS "${last_output}")
if(NOT last_output MATCHES "estimator camera_then_rangers on 2 case\\(s\\)" OR NOT last_output MATCHES "valid [1-4] of 4 observations")
  message(FATAL_ERROR "unexpected embed_estimator output: ${last_output}")
endif()

# The vehicle path: the installed `trifuse fit` saves an estimator fitted on the data, and
# embed_estimator loads it ({file: ...}, no fit) and streams every frame.
file(WRITE "${WORK_DIR}/fit.yaml" "name: fit\ndatasets:\n  small: {dir: data}\nprotocols:\n  - {type: paper, split: random}\n"
     "estimators:\n  - {type: acoustic_trilateration, name: rangers}\n")
run("fit" "${prefix}/bin/trifuse" -q fit "${WORK_DIR}/fit.yaml" --out "${WORK_DIR}/fitted")
if(NOT last_output MATCHES "verified: the saved estimator answers as the fitted one on [1-9]")
  message(FATAL_ERROR "unexpected trifuse fit output: ${last_output}")
endif()
file(WRITE "${WORK_DIR}/vehicle.yaml" "estimator: {file: fitted/estimator.yaml}\nfit_fraction: 0\n")
run("run embed_estimator on the saved estimator" "${WORK_DIR}/embed/embed_estimator" "${WORK_DIR}/vehicle.yaml" "${WORK_DIR}/data")
message(STATUS "${last_output}")
if(NOT last_output MATCHES "estimator rangers on 2 case\\(s\\)" OR NOT last_output MATCHES "valid [1-8] of 8 observations")
  message(FATAL_ERROR "unexpected embed_estimator output on the saved estimator: ${last_output}")
endif()
