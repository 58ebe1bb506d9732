# SPDX-License-Identifier: GPL-3.0-or-later
# The smoke test of bench_app_shapes (CTest "bench.app_shapes.quick"): runs
# it with --quick and fails unless it exits 0 and prints its Markdown table,
# header and "worst" row. CTest's PASS_REGULAR_EXPRESSION would ignore the
# exit status, and the status is what says that a conservation error or an
# engine exception happened.
#
#   cmake -DPROGRAM=<bench_app_shapes> -P smoke_app_shapes.cmake
if(NOT PROGRAM)
  message(FATAL_ERROR "smoke_app_shapes.cmake: set -DPROGRAM=<path of bench_app_shapes>")
endif()
execute_process(COMMAND "${PROGRAM}" --quick
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
message("${err}")
if(NOT status EQUAL 0)
  message(FATAL_ERROR "bench_app_shapes --quick exited with status ${status}")
endif()
foreach(line "| shape | machining s | cycles | RTF |" "| **worst** |")
  string(FIND "${out}" "${line}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "bench_app_shapes --quick printed no line starting \"${line}\"")
  endif()
endforeach()
