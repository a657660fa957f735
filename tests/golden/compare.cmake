# Golden summary test (ctest label "golden"): runs one scenario through the CLI and compares its
# summary.json with the stored pre-port one, line by line as nlohmann::json prints it (keys
# sorted, numbers as printed: the run is deterministic, so equal means bit-identical). Lines of
# the fields that depend on the wall clock or the run folder are left out on both sides.
#   cmake -DTANDEM=<binary> -DSCENARIO=<yaml> -DSEED=<n> -DGOLDEN=<json> -DOUT=<dir> [-DEXPECT_PASS=1]
#         [-DGOLDEN_CSV=<csv>] -P compare.cmake
# GOLDEN_CSV: the run's cycles.csv (scheduling runs) must equal that file byte for byte too.
# EXPECT_PASS=1 also requires exit 0 (the scenario's own checks passed): the "full" runs of the
# shipped safety scenarios are their seed-1 golden runs, so CI runs each of them once.
cmake_minimum_required(VERSION 3.20)
foreach(v TANDEM SCENARIO SEED GOLDEN OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "compare.cmake: -D${v}= is required")
  endif()
endforeach()

execute_process(COMMAND ${TANDEM} run ${SCENARIO} --seed ${SEED} --json --out ${OUT}
                OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr RESULT_VARIABLE rc)
# Exit 1 only says a check failed, which the golden file records too; 2 and above are errors.
if(NOT rc EQUAL 0 AND NOT rc EQUAL 1)
  message(FATAL_ERROR "tandem run ${SCENARIO} --seed ${SEED} exited ${rc}:\n${stderr}")
endif()
if(EXPECT_PASS AND NOT rc EQUAL 0)
  message(FATAL_ERROR "tandem run ${SCENARIO} --seed ${SEED}: its checks failed (exit ${rc}):\n${stdout}")
endif()
string(JSON folder ERROR_VARIABLE json_error GET "${stdout}" run_folder)
if(json_error)
  message(FATAL_ERROR "no run_folder in the output of tandem run: ${json_error}\n${stdout}")
endif()

# plan_solve_time_s: the scheduling runner's wall time of the layer-1 solve; replan_wall_*: the
# cell-assembly runner's wall time of its budgeted re-plans.
set(wall_clock_keys "\"wall_time_s\"" "\"real_time_factor\"" "\"run_folder\"" "\"plan_solve_time_s\""
    "\"replan_wall_p50_ms\"" "\"replan_wall_p95_ms\"")
function(read_summary path out_var)
  # Characters CMake lists treat specially (';' separates, brackets group) are masked first.
  file(READ ${path} text)
  string(REPLACE ";" "<semicolon>" text "${text}")
  string(REPLACE "[" "<lbracket>" text "${text}")
  string(REPLACE "]" "<rbracket>" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(kept "")
  foreach(line IN LISTS lines)
    set(skip FALSE)
    foreach(key IN LISTS wall_clock_keys)
      string(FIND "${line}" "${key}:" at)
      if(at GREATER -1)
        set(skip TRUE)
      endif()
    endforeach()
    if(NOT skip)
      # The last entry of an object loses its comma when its successor was left out.
      string(REGEX REPLACE ",$" "" line "${line}")
      list(APPEND kept "${line}")
    endif()
  endforeach()
  set(${out_var} "${kept}" PARENT_SCOPE)
endfunction()

read_summary(${GOLDEN} expected)
read_summary(${folder}/summary.json actual)
if(NOT expected STREQUAL actual)
  list(LENGTH expected n_expected)
  list(LENGTH actual n_actual)
  set(diff "")
  math(EXPR last "${n_expected} - 1")
  foreach(i RANGE ${last})
    list(GET expected ${i} e)
    if(i LESS n_actual)
      list(GET actual ${i} a)
    else()
      set(a "<missing>")
    endif()
    if(NOT e STREQUAL a)
      string(APPEND diff "\n  golden: ${e}\n  now:    ${a}")
    endif()
  endforeach()
  if(NOT n_expected EQUAL n_actual)
    string(APPEND diff "\n  ${n_expected} lines in the golden file, ${n_actual} now")
  endif()
  string(REPLACE "<semicolon>" ";" diff "${diff}")
  string(REPLACE "<lbracket>" "[" diff "${diff}")
  string(REPLACE "<rbracket>" "]" diff "${diff}")
  message(FATAL_ERROR "summary of ${SCENARIO} seed ${SEED} differs from ${GOLDEN}:${diff}\n"
                      "(run folder: ${folder})")
endif()
if(GOLDEN_CSV)
  file(READ ${GOLDEN_CSV} expected_csv)
  file(READ ${folder}/cycles.csv actual_csv)
  if(NOT expected_csv STREQUAL actual_csv)
    message(FATAL_ERROR "cycles.csv of ${SCENARIO} seed ${SEED} differs from ${GOLDEN_CSV}\n"
                        "(run folder: ${folder}; compare with: diff ${GOLDEN_CSV} ${folder}/cycles.csv)")
  endif()
endif()
message(STATUS "summary of ${SCENARIO} seed ${SEED} matches ${GOLDEN}")
