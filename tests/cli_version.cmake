# `granmix --version` and `granmix --help`, as a user reads them:
# - --version prints "granmix <version> (git <commit>, <date>)" in a git
#   checkout, and cmake/version.cmake falls back to "(built without git:
#   commit unknown)" for a source tree without .git (a release tarball);
# - --help names every program granmix builds (granmix-viewer too) and every
#   command.
#
# Run by ctest:
#   cmake -DGRANMIX=<granmix binary> -DSOURCE=<source dir> -DWORK=<scratch dir> -P cli_version.cmake
cmake_minimum_required(VERSION 3.25)

set(failures "")

execute_process(COMMAND "${GRANMIX}" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(STRIP "${out}" out)
if(NOT rc EQUAL 0)
  list(APPEND failures "--version: exit status ${rc}: ${err}")
elseif(EXISTS "${SOURCE}/.git")
  if(NOT out MATCHES "^granmix [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [0-9a-f]+(-dirty)?, [0-9]+-[0-9]+-[0-9]+\\)$")
    list(APPEND failures "--version in a git checkout printed '${out}'")
  endif()
  execute_process(COMMAND git -C "${SOURCE}" rev-parse --short=7 HEAD OUTPUT_VARIABLE head
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(FIND "${out}" "git ${head}" at)
  if(at EQUAL -1)
    list(APPEND failures "--version '${out}' does not name the checkout's commit ${head}")
  endif()
endif()
message(STATUS "granmix --version: ${out}")

# A source tree without .git: the fallback text.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/tree")
execute_process(COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${WORK}/tree -DVERSION=9.8.7 -DOUT=${WORK}/version.cpp
                        -P "${SOURCE}/cmake/version.cmake" RESULT_VARIABLE rc)
file(READ "${WORK}/version.cpp" generated)
string(FIND "${generated}" "\"9.8.7 (built without git: commit unknown)\"" at)
if(NOT rc EQUAL 0 OR at EQUAL -1)
  list(APPEND failures "version.cmake without .git wrote:\n${generated}")
endif()

execute_process(COMMAND "${GRANMIX}" --help RESULT_VARIABLE rc OUTPUT_VARIABLE help ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  list(APPEND failures "--help: exit status ${rc}: ${err}")
endif()
foreach(name granmix-viewer run bench validate campaign info render figures export)
  if(NOT help MATCHES "\n  ${name} ")
    list(APPEND failures "--help does not name '${name}'")
  endif()
endforeach()

if(failures)
  string(REPLACE ";" "\n  " f "${failures}")
  message(FATAL_ERROR "cli_version:\n  ${f}\n--help was:\n${help}")
endif()
