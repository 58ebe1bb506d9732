# cmake -DGLASSGRIND=<binary> -DSUBCOMMAND=<name or empty> -DPROGRAM=<what help2man runs>
#       -DHELP2MAN=<help2man> -DINCLUDE=<man.h2m> -DOUTPUT=<page.1.gz> [-DDATE=<epoch s>] -P make_man.cmake
# One man page from --help, compressed as Debian installs them (gzip -9n):
# the NAME line is the command's own description in `glassgrind --help`
# (the program's first line for glassgrind(1)).
# SPDX-License-Identifier: GPL-3.0-or-later
execute_process(COMMAND "${GLASSGRIND}" --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${GLASSGRIND} --help failed (${rc})")
endif()
if(SUBCOMMAND STREQUAL "")
  # up to the reference in parentheses
  string(REGEX MATCH "^glassgrind: ([^(\n]*[^ (\n])" _ "${help}")
else()
  string(REGEX MATCH "\n  ${SUBCOMMAND} +([^\n]*)" _ "${help}")
endif()
set(summary "${CMAKE_MATCH_1}")
if(summary STREQUAL "")
  message(FATAL_ERROR "no description of '${SUBCOMMAND}' in `glassgrind --help`")
endif()
string(REGEX REPLACE "\\.gz$" "" page "${OUTPUT}")
# -DDATE=<seconds since the epoch> dates the page (help2man reads SOURCE_DATE_EPOCH)
set(date_env "")
if(DATE MATCHES "^[0-9]+$")
  set(date_env "SOURCE_DATE_EPOCH=${DATE}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -E env ${date_env} LC_ALL=C.UTF-8
    "${HELP2MAN}" --no-info --no-discard-stderr "--include=${INCLUDE}" "--name=${summary}"
    "--output=${page}" "${PROGRAM}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE "${page}")
  message(FATAL_ERROR "help2man failed on ${PROGRAM} (${rc})")
endif()
# -n: no name or time stamp in the archive, so a rebuild makes the same bytes
execute_process(COMMAND gzip -9nf "${page}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT EXISTS "${OUTPUT}")
  message(FATAL_ERROR "gzip failed on ${page} (${rc})")
endif()
