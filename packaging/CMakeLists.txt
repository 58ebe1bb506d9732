# The man pages (help2man) and the bash completion, both made from the
# binary's --help, so they list exactly its commands and options.
# SPDX-License-Identifier: GPL-3.0-or-later

# The subcommands with a man page glassgrind-<name>(1) (tests/install
# checks the list against `glassgrind --help`).
set(GLASSGRIND_SUBCOMMANDS plan corner simulate render check)

find_program(GLASSGRIND_HELP2MAN help2man)
if(NOT GLASSGRIND_HELP2MAN)
  message(WARNING "help2man not found (scripts/setup-debian.sh installs it): no man pages, "
    "and the package test fails")
else()
  set(man_dir "${CMAKE_CURRENT_BINARY_DIR}/man")
  # the pages' date: the commit's (a rebuild of a commit makes the same
  # pages), else help2man's default, today
  set(man_date "")
  find_package(Git QUIET)
  if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
    execute_process(COMMAND "${GIT_EXECUTABLE}" log -1 --format=%ct
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE man_date
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  set(pages "")
  foreach(sub "" ${GLASSGRIND_SUBCOMMANDS})
    if(sub STREQUAL "")
      set(page glassgrind)
      set(program "$<TARGET_FILE:glassgrind>")
    else()
      set(page glassgrind-${sub})
      # help2man names the page after the first word of --version: a
      # glassgrind-<sub> wrapper runs `glassgrind <sub>`, and its --version
      # says glassgrind-<sub>
      set(program "${man_dir}/${page}")
      file(GENERATE OUTPUT "${program}"
        CONTENT "#!/bin/sh\nif [ \"$1\" = --version ]; then \"$<TARGET_FILE:glassgrind>\" --version | sed 's/^glassgrind/${page}/'; exit; fi\nexec \"$<TARGET_FILE:glassgrind>\" ${sub} \"$@\"\n"
        FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
    endif()
    add_custom_command(OUTPUT "${man_dir}/${page}.1.gz"
      COMMAND "${CMAKE_COMMAND}" "-DGLASSGRIND=$<TARGET_FILE:glassgrind>" "-DSUBCOMMAND=${sub}"
        "-DPROGRAM=${program}" "-DHELP2MAN=${GLASSGRIND_HELP2MAN}"
        "-DINCLUDE=${CMAKE_CURRENT_SOURCE_DIR}/man.h2m" "-DOUTPUT=${man_dir}/${page}.1.gz" "-DDATE=${man_date}"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/make_man.cmake"
      DEPENDS glassgrind "${program}" "${CMAKE_CURRENT_SOURCE_DIR}/man.h2m" "${CMAKE_CURRENT_SOURCE_DIR}/make_man.cmake"
      COMMENT "help2man: ${page}.1.gz" VERBATIM)
    list(APPEND pages "${man_dir}/${page}.1.gz")
  endforeach()
  add_custom_target(glassgrind_man ALL DEPENDS ${pages})
  install(FILES ${pages} DESTINATION "${CMAKE_INSTALL_MANDIR}/man1" COMPONENT Runtime)
endif()

set(completion "${CMAKE_CURRENT_BINARY_DIR}/glassgrind.bash")
add_custom_command(OUTPUT "${completion}"
  COMMAND "${CMAKE_COMMAND}" "-DGLASSGRIND=$<TARGET_FILE:glassgrind>"
    "-DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/glassgrind.bash.in" "-DOUTPUT=${completion}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/make_completion.cmake"
  DEPENDS glassgrind "${CMAKE_CURRENT_SOURCE_DIR}/glassgrind.bash.in"
    "${CMAKE_CURRENT_SOURCE_DIR}/make_completion.cmake"
  COMMENT "bash completion from --help" VERBATIM)
add_custom_target(glassgrind_completion ALL DEPENDS "${completion}")
install(FILES "${completion}" RENAME glassgrind
  DESTINATION "${CMAKE_INSTALL_DATADIR}/bash-completion/completions" COMPONENT Runtime)
