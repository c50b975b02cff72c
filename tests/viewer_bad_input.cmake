# granmix-viewer with bad options or a bad config: exit status 2 and a
# message naming what is wrong, before any window is opened (DISPLAY is unset,
# so nothing here may need an X server).
#
# Run by ctest:
#   cmake -DVIEWER=<granmix-viewer binary> -DCONFIG=<a config> -P viewer_bad_input.cmake
cmake_minimum_required(VERSION 3.25)

if(NOT DEFINED VIEWER OR NOT EXISTS "${VIEWER}")
  message(FATAL_ERROR "viewer_bad_input.cmake: pass -DVIEWER=<granmix-viewer binary>")
endif()

# each case: "ARGUMENTS|what the message must name"
set(cases
  "--size 100000x100000|--size"   # once a raw X error (X windows stop at 32767)
  "--size 10x10|--size"
  "--size 800x600x3|--size"
  "--size 4294967312x64|--size"  # wrapped to 16 x 64
  "--size +64x64|--size"
  "--speed -1|--speed"
  "--color rainbow|--color"
  "--color spin|--color spin needs rough spheres"  # the config's spheres are smooth
  "--set system.particles=0|system.particles"
  "--screenshot /nonexistent-granmix-dir/s.png|does not exist"  # once created the directory, exit 0
  "--screenshot shot.jpg|.png"
  "--screenshot shot|.png")
foreach(case IN LISTS cases)
  string(FIND "${case}" "|" bar)
  string(SUBSTRING "${case}" 0 ${bar} shown)
  math(EXPR after "${bar} + 1")
  string(SUBSTRING "${case}" ${after} -1 named)
  separate_arguments(args UNIX_COMMAND "${shown}")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY "${VIEWER}" "${CONFIG}" ${args} --frames 1
    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  if(NOT status EQUAL 2 OR NOT err MATCHES "granmix-viewer: error: ")
    message(FATAL_ERROR "granmix-viewer ${shown}: exit status ${status}, expected 2 with a message:\n${out}${err}")
  endif()
  string(FIND "${err}" "${named}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "granmix-viewer ${shown}: the message does not name ${named}:\n${err}")
  endif()
endforeach()
# and a good size gets past the check (to the missing display: exit status 1)
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY "${VIEWER}" "${CONFIG}" --size 64x48 --frames 1
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT status EQUAL 1 OR err MATCHES "--size")
  message(FATAL_ERROR "granmix-viewer --size 64x48: exit status ${status}, expected 1 (no display):\n${out}${err}")
endif()
if(EXISTS "/nonexistent-granmix-dir")
  message(FATAL_ERROR "granmix-viewer --screenshot created /nonexistent-granmix-dir")
endif()
message(STATUS "bad viewer options: exit status 2, named")
