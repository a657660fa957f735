# Modules, bottom-up; each links only the ones below it (DESIGN.md §1).

# Test support: the malloc guard replaces malloc & co., so it is linked into test binaries only.
add_library(tandem_test_support STATIC core/malloc_guard.cpp)
target_include_directories(tandem_test_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(tandem_test_support PRIVATE ${TANDEM_WARNINGS})

tandem_module(core
  DEPS Eigen3::Eigen yaml-cpp fmt::fmt)

tandem_module(model
  DEPS tandem_core kdl_iface ${urdfdom_LIBRARIES})
target_include_directories(tandem_model PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(tandem_model PRIVATE TANDEM_DATA_DIR="${TANDEM_DATA_DIR}")

tandem_module(estimation
  DEPS tandem_core
  TEST_DEPS tandem_sim)  # the fusion's tests run on simulated people and cameras

tandem_module(motion
  DEPS tandem_model)

tandem_module(interaction
  DEPS tandem_estimation tandem_motion tandem_model)

tandem_module(scheduling
  DEPS tandem_core PkgConfig::CBC)

tandem_module(prediction
  DEPS tandem_estimation tandem_core)

# Whole-body safety barriers (ch. 6). ALGLIB (GPL) is the QP oracle of its tests only.
tandem_module(safety
  DEPS tandem_estimation tandem_model
  TEST_DEPS alglib_iface)

tandem_module(sim
  DEPS tandem_model mujoco::mujoco)

# The cell's runtime: driver interface and drivers, executors, stages, recorder, event log.
# DDS (dds_*): Cyclone's C API and the idlc-generated wire types (interfaces/).
tandem_module(runtime
  DEPS tandem_sim tandem_interaction tandem_safety tandem_prediction tandem_scheduling
       tandem_wire_types)

tandem_module(app
  DEPS tandem_runtime tandem_sim tandem_interaction tandem_scheduling tandem_prediction tandem_safety nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog
       Threads::Threads)

# The live server serves the npm packages the page imports (/vendor/three, /vendor/uplot); the
# runners copy three.js from there into report.html's offline replay.
target_compile_definitions(tandem_app PRIVATE TANDEM_NPM_DIR="${PROJECT_BINARY_DIR}/npm/node_modules")

add_executable(tandem app/main.cpp)
target_compile_options(tandem PRIVATE ${TANDEM_WARNINGS})
target_link_libraries(tandem PRIVATE tandem_app)
tandem_use_pch(tandem lib)
set_target_properties(tandem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# A second DDS vendor for the wire-compatibility tests only: eProsima Fast DDS (ROS 2's default
# middleware) with its own hand-written ROS 2 types (tests/fastdds/fastdds_peer.cpp), no Tandem code.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
add_executable(tandem_fastdds_peer ${PROJECT_SOURCE_DIR}/tests/fastdds/fastdds_peer.cpp)
target_compile_options(tandem_fastdds_peer PRIVATE ${TANDEM_WARNINGS})
target_link_libraries(tandem_fastdds_peer PRIVATE fastrtps fastcdr)

# The CLI tests run the real binary (and the DDS interop tests the Fast DDS peer).
if(TARGET tandem_app_tests)
  add_dependencies(tandem_app_tests tandem tandem_fastdds_peer)
  target_compile_definitions(tandem_app_tests PRIVATE TANDEM_BINARY="$<TARGET_FILE:tandem>"
                             TANDEM_FASTDDS_PEER="$<TARGET_FILE:tandem_fastdds_peer>")
endif()

# Every shipped safety scenario in full (all its people and its whole duration) through the CLI,
# under the ctest label "full" (issue 15); `make test` runs all of ctest, so these too. A full run
# must pass the scenario's checks (exit 0). With a golden summary for seed 1 (the scenarios' own
# seed) the full run is that golden test too (below), so CI runs each of them once.
# Wall times: docs/safety-barriers.md.
file(GLOB TANDEM_SAFETY_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/safety-*.yaml)
set(TANDEM_FULL_STEMS "")
foreach(scenario ${TANDEM_SAFETY_SCENARIOS})
  get_filename_component(stem ${scenario} NAME_WE)
  list(APPEND TANDEM_FULL_STEMS ${stem})
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/tests/golden/${stem}-seed1.json)
    add_test(NAME full.${stem}
             COMMAND tandem run ${scenario} --json --out ${PROJECT_BINARY_DIR}/full-runs
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(full.${stem} PROPERTIES LABELS full TIMEOUT 900)
  endif()
endforeach()

# Golden summaries (issue 17): the runners ported onto the runtime give the pre-port summary.json
# per seed, every field but the wall-clock ones compared exactly (tests/golden/compare.cmake).
# One stored file tests/golden/<scenario>-seed<N>.json per run, all of them run (about 10 s in
# all on this 2-core machine; tests/golden/README.md); ctest label "golden".
# TANDEM_GOLDEN_SEEDS narrows them if CI needs the time (e.g. -DTANDEM_GOLDEN_SEEDS=1).
set(TANDEM_GOLDEN_SEEDS "1;2;3" CACHE STRING "seeds of the golden summary tests")
# The slowest goldens (16-30 s a run on this 2-core machine) run only as their seed-1 "full" run
# by default, to keep `bash .ci/run` under its 20 minutes; -DTANDEM_GOLDEN_ALL=ON runs them all
# (before a release, or after a change to their runner). tests/golden/README.md.
set(TANDEM_GOLDEN_SLOW "safety-pick-place;safety-pick-place-ideal-tracking;scheduling-elevator-panel"
    CACHE STRING "scenarios whose goldens other than the full run are left to TANDEM_GOLDEN_ALL")
option(TANDEM_GOLDEN_ALL "Run every golden summary test, the slow ones too" OFF)
file(GLOB TANDEM_GOLDEN_SUMMARIES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/golden/*.json)
foreach(golden ${TANDEM_GOLDEN_SUMMARIES})
  get_filename_component(name ${golden} NAME_WE)
  if(NOT name MATCHES "^(.+)-seed([0-9]+)$")
    message(FATAL_ERROR "golden summary ${golden}: expected <scenario>-seed<N>.json")
  endif()
  set(stem ${CMAKE_MATCH_1})
  set(seed ${CMAKE_MATCH_2})
  set(full FALSE)
  if(stem IN_LIST TANDEM_FULL_STEMS AND seed EQUAL 1)
    set(full TRUE)
  endif()
  if(NOT seed IN_LIST TANDEM_GOLDEN_SEEDS AND NOT full)
    continue()
  endif()
  if(stem IN_LIST TANDEM_GOLDEN_SLOW AND NOT full AND NOT TANDEM_GOLDEN_ALL)
    continue()
  endif()
  if(full)
    set(test_name full.${stem})
    set(labels "full;golden")
  else()
    set(test_name golden.${name})
    set(labels golden)
  endif()
  # A stored cycles.csv next to the summary (scheduling runs) is compared too.
  set(golden_csv "")
  if(EXISTS ${PROJECT_SOURCE_DIR}/tests/golden/${name}.cycles.csv)
    set(golden_csv ${PROJECT_SOURCE_DIR}/tests/golden/${name}.cycles.csv)
  endif()
  add_test(NAME ${test_name}
           COMMAND ${CMAKE_COMMAND} -DTANDEM=$<TARGET_FILE:tandem>
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/${stem}.yaml -DSEED=${seed}
                   -DGOLDEN=${golden} -DOUT=${PROJECT_BINARY_DIR}/golden-runs -DEXPECT_PASS=${full}
                   -DGOLDEN_CSV=${golden_csv}
                   -P ${PROJECT_SOURCE_DIR}/tests/golden/compare.cmake)
  set_tests_properties(${test_name} PROPERTIES LABELS "${labels}" TIMEOUT 900)
  # Under the sanitizers a cell-assembly run's budgeted layer-1 re-plans (0.1 s of wall time,
  # replan.budget) run out of time: measured p50 138 ms under ASan against 2.6 ms in Release, so
  # CBC hands back its incumbent with a gap (0.086) and the run takes another course (3 re-plans
  # instead of 2). The comparison with the Release golden would measure the slowdown, not the
  # code; ctest lists the test as Not Run (Disabled) there. README.md, "make test-sanitize".
  if(TANDEM_SANITIZE AND stem MATCHES "^cell-assembly")
    set_tests_properties(${test_name} PROPERTIES DISABLED TRUE)
  endif()
endforeach()

# Node tests (web/test/*.test.cjs): our MCAP logs, Foxglove WebSocket server and page checked with
# the ecosystem's own libraries (npm packages installed into build/npm by scripts/install-deps.sh).
# CommonJS, so NODE_PATH finds the packages. ctest label "node"; they run the real binary
# (TANDEM_BINARY) and write what they produce under build/node-out.
find_program(TANDEM_NODE node REQUIRED)
file(GLOB TANDEM_NODE_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/test/*.test.cjs)
foreach(test_file ${TANDEM_NODE_TESTS})
  get_filename_component(test_stem ${test_file} NAME)
  string(REGEX REPLACE "\\.test\\.cjs$" "" test_stem ${test_stem})
  add_test(NAME node.${test_stem} COMMAND ${TANDEM_NODE} --test ${test_file}
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(node.${test_stem} PROPERTIES LABELS node TIMEOUT 300
    ENVIRONMENT "NODE_PATH=${PROJECT_BINARY_DIR}/npm/node_modules;TANDEM_BINARY=$<TARGET_FILE:tandem>;TANDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TANDEM_NODE_OUT=${PROJECT_BINARY_DIR}/node-out")
endforeach()
# The page test measures a frame rate: Chromium's renderer and its software GL (SwiftShader)
# and the server need both cores, so ctest runs it beside nothing else.
if(TEST node.page)
  set_tests_properties(node.page PROPERTIES PROCESSORS 2)
endif()
# The node fault test runs two processes in wall time (a 1 kHz loop paced to the clock and its
# tracking node) and checks a stop latency: beside CPU-bound tests it would measure the load.
if(TEST node.node-faults)
  set_tests_properties(node.node-faults PROPERTIES RUN_SERIAL TRUE)
endif()
# Likewise the assembly cell's scheduler node killed and restarted (wall-time paced, a lease).
if(TEST node.cell-node-faults)
  set_tests_properties(node.cell-node-faults PROPERTIES RUN_SERIAL TRUE)
endif()

# The sanitizer stage of CI (Makefile: test-sanitize-ci) builds the algorithm, simulation and
# runtime modules' tests. One target that depends on them all: `cmake --build --target a b c`
# builds its targets one after another (CMake's top-level Makefile is .NOTPARALLEL), which left
# one of the two cores idle for most of the 9 min sanitized build.
add_custom_target(tandem_sanitize_ci_tests)
add_dependencies(tandem_sanitize_ci_tests tandem_core_tests tandem_model_tests tandem_estimation_tests
                 tandem_motion_tests tandem_interaction_tests tandem_scheduling_tests
                 tandem_prediction_tests tandem_safety_tests tandem_sim_tests tandem_runtime_tests)

# The tests that run an RSI link in wall time (two processes exchanging 4 ms cycles) run alone
# (RUN_SERIAL): beside two CPU-bound tests on the 2 cores the link went late (36 late packets
# in a clean-clone CI run), the cell's drive fell behind and the force interlock tripped. The
# tests are discovered from the binaries at build time, so their properties are set from a file
# ctest includes after the discovered lists.
set(TANDEM_REALTIME_LINK_TESTS
    WalkthroughRsi.TaughtAndPlayedBackThroughRsiMatchesTheInProcessRun
    WalkthroughRsi.ControllerThatStopsSendingEndsTheRunNamingTheDriverFault
    RsiCli.CheckAgainstTheFakeControllerEndsWithStop
    RsiFakeController.RobotFollowsTheCommandedOffsetWithinItsLimits
    RsiFakeController.LateAnswersBeyondTheLimitStopItAndTheDriverTimesOut
    RsiFakeController.MujocoCellTracksTheCorrection
    RsiFakeController.TheCellsDriveGetsARampAtItsOwnRateNotA4msStaircase)
set(realtime_link_script ${PROJECT_BINARY_DIR}/realtime_link_tests.cmake)
file(WRITE ${realtime_link_script} "# generated by src/tandem/CMakeLists.txt (a renamed test must be renamed there too)\n")
foreach(t ${TANDEM_REALTIME_LINK_TESTS})
  file(APPEND ${realtime_link_script} "set_tests_properties(${t} PROPERTIES RUN_SERIAL TRUE)\n")
endforeach()
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${realtime_link_script})
