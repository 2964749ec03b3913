# SPDX-License-Identifier: MIT
# Runs pks-bag-dump on a recording (cmake -DDUMP=... -DBAG=... -P check_bag_dump.cmake) and checks
# the summary and the JSON Lines output against SOURCE.md's facts for sample_bags_baseline.bag.
execute_process(COMMAND ${DUMP} ${BAG} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pks-bag-dump failed (${rc}): ${err}")
endif()
foreach(want "messages: 320" "topic predikct  type std_msgs/String" "span: 3.586 s"
        "chunks: 1 \\(none: 1, bz2: 0\\)")
  if(NOT out MATCHES "${want}")
    message(FATAL_ERROR "summary lacks '${want}':\n${out}")
  endif()
endforeach()

execute_process(COMMAND ${DUMP} ${BAG} --json RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pks-bag-dump --json failed (${rc}): ${err}")
endif()
string(REGEX MATCHALL "[^\n]+" lines "${out}")
list(LENGTH lines n)
if(NOT n EQUAL 320)
  message(FATAL_ERROR "--json printed ${n} lines, expected 320")
endif()
list(GET lines 0 first)
set(want_first [=[{"t":1645574274.298079634,"topic":"predikct","joint_state":[1.198,1.395,-0.25,1.746,-3.092,-1.475,-3.062],"teleop_command":[0.078,0.017,0,0,0,0],"joint_velocity_command":[-0.004,-0.081,-0.222,0.054,-0.038,-0.035,-0.21],"null_vector":[0,0,0,0,0,0,0]}]=])
if(NOT first STREQUAL want_first)
  message(FATAL_ERROR "first JSON line:\n${first}\nexpected:\n${want_first}")
endif()
foreach(line IN LISTS lines)
  string(JSON t ERROR_VARIABLE jerr GET "${line}" t)
  if(jerr)
    message(FATAL_ERROR "not JSON: ${line} (${jerr})")
  endif()
  string(JSON nq LENGTH "${line}" joint_velocity_command)
  if(NOT nq EQUAL 7)
    message(FATAL_ERROR "joint_velocity_command of ${nq} numbers: ${line}")
  endif()
endforeach()

# Errors go to stderr with a non-zero status.
execute_process(COMMAND ${DUMP} ${CMAKE_CURRENT_LIST_FILE} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "bad magic")
  message(FATAL_ERROR "a non-bag file gave status ${rc}, stderr '${err}'")
endif()
message(STATUS "pks-bag-dump: summary, 320 JSON lines and the error path as expected")
