# cmake -DBUILD_DIR=<dasr build> -DWORK_DIR=<scratch> -DCONSUMER_DIR=<tests/install/consumer>
#       -DEXAMPLE_DIR=<examples/custom_planner> -DVERSION=<x.y.z> -P run_install_test.cmake
# Installs the build into a fresh prefix, checks `bin/dasr --version`, then configures, builds and
# runs the outside project in CONSUMER_DIR against that prefix and checks what it prints; then the
# same for the custom-planner example (README "Testing your own controller"): its program runs its
# scenario, lists its planner's option, and runs its campaign into a ledger of every trial.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${what} failed (${code}):\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

function(expect what text pattern)
  if(NOT text MATCHES "${pattern}")
    message(FATAL_ERROR "${what}: expected output matching\n  ${pattern}\ngot\n  ${text}")
  endif()
  message(STATUS "${what}: ${text}")
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer)
file(REMOVE_RECURSE ${WORK_DIR})

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file bin/dasr lib/libdasr_engine.a lib/libdasr_analysis.a lib/libdasr_reports.a lib/libdasr_cluster.a
             include/dasr/campaign/campaign.h include/dasr/notation.h include/dasr/common/version.h
             include/dasr/analysis/early_stop.h include/dasr/reports/campaign_report.h
             lib/cmake/dasr/dasrConfig.cmake lib/cmake/dasr/dasrConfigVersion.cmake)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "cmake --install did not install ${file}")
  endif()
endforeach()

run("dasr --version" ${prefix}/bin/dasr --version)
string(STRIP "${output}" version_line)
expect("dasr --version" "${version_line}" "^dasr ${VERSION}$")

run("configuring the consumer" ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${consumer_build} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release)
run("building the consumer" ${CMAKE_COMMAND} --build ${consumer_build})
run("running the consumer" ${consumer_build}/consumer)
string(STRIP "${output}" consumer_line)
string(REPLACE "." "[.]" version_pattern "${VERSION}")
expect("consumer" "${consumer_line}"
       "^dasr ${version_pattern}: robot paper, 438[.]000 kg; S1 p_NE = \\[0[.]7864, 0[.]3012, 0[.]4807\\] m; 22 of 22: at least 0[.]901 at 90%$")

# The custom-planner example: its own dasr with the planner "resolved_rate".
set(example_build ${WORK_DIR}/custom_planner)
run("configuring the example" ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${example_build} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release)
run("building the example" ${CMAKE_COMMAND} --build ${example_build})
set(my_dasr ${example_build}/my_dasr)
run("my_dasr list" ${my_dasr} list)
expect("my_dasr list" "${output}" "resolved_rate +resolved-rate control of the end effector")
run("my_dasr params" ${my_dasr} params ${EXAMPLE_DIR}/scenario.toml)
expect("my_dasr params" "${output}" "planner[.]options[.]damping +m +0[.]01")
run("my_dasr scenario" ${my_dasr} scenario ${EXAMPLE_DIR}/scenario.toml)
expect("my_dasr scenario" "${output}" "^S1_resolved_rate: resolved_rate completed: max/final end-effector error")
run("my_dasr run" ${my_dasr} run ${EXAMPLE_DIR}/campaign.toml --out ${WORK_DIR}/run --threads 2 --no-report)
expect("my_dasr run" "${output}" "24 of 24 trials")
run("my_dasr export" ${my_dasr} export ${WORK_DIR}/run --output -)
string(REGEX MATCHALL "\n[0-9]+," rows "${output}")
list(LENGTH rows row_count)
if(NOT row_count EQUAL 24)
  message(FATAL_ERROR "my_dasr export: expected 24 trial rows, got ${row_count}:\n${output}")
endif()
expect("my_dasr export" "${output}" "planner[.]options[.]damping")
file(REMOVE_RECURSE ${WORK_DIR})
