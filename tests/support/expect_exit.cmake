# Runs one command and checks both its exit code and its output, which ctest cannot do at once
# (PASS_REGULAR_EXPRESSION alone ignores the exit code):
#
#   cmake -DEXPECT_EXIT=<code> -DEXPECT_MATCH=<regex> [-DEXPECT_SECONDS=<s>] -P expect_exit.cmake -- <command...>
#
# EXPECT_MATCH is a CMake regular expression searched in stdout and stderr together. The command
# is killed after EXPECT_SECONDS (default 10): a hang fails the test instead of stalling the suite.
if(NOT DEFINED EXPECT_EXIT OR NOT DEFINED EXPECT_MATCH)
  message(FATAL_ERROR "expect_exit.cmake needs -DEXPECT_EXIT=<code> and -DEXPECT_MATCH=<regex>")
endif()
if(NOT DEFINED EXPECT_SECONDS)
  set(EXPECT_SECONDS 10)
endif()

set(command "")
set(after_separator OFF)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE 0 ${last})
  if(after_separator)
    list(APPEND command "${CMAKE_ARGV${i}}")
  elseif(CMAKE_ARGV${i} STREQUAL "--")
    set(after_separator ON)
  endif()
endforeach()
if(NOT command)
  message(FATAL_ERROR "expect_exit.cmake: no command after --")
endif()

string(TIMESTAMP start "%s%f")
execute_process(COMMAND ${command} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT ${EXPECT_SECONDS})
string(TIMESTAMP end "%s%f")
math(EXPR elapsed_ms "(${end} - ${start}) / 1000")
string(REPLACE ";" " " shown "${command}")
message("command: ${shown}\nexit: ${code} after ${elapsed_ms} ms\nstdout:\n${out}\nstderr:\n${err}")

if(NOT code STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "expected exit code ${EXPECT_EXIT}, got '${code}' after ${elapsed_ms} ms")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT_MATCH}")
  message(FATAL_ERROR "the output does not match '${EXPECT_MATCH}'")
endif()
