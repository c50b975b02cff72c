# The live viewer's memory grows with what it simulated, not with the
# configured run: the scripted mode at run.time = 2,000 and at 100,000 (the
# same wall-clock work, 40 frames of 10,000 particles) must print a
# peak_rss_mb within 1.5 times of each other. Under Xvfb with Mesa's
# software OpenGL.
# Inputs: -DVIEWER= -DXVFB_RUN= -DCONFIG= -DWORK=
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(ENV{LIBGL_ALWAYS_SOFTWARE} 1)

# The whole megabytes of the viewer's peak_rss_mb at run.time = TIME, in OUT.
function(peak_rss_at time out)
  execute_process(
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24"
            ${VIEWER} ${CONFIG} --set system.particles=10000 --set run.time=${time}
            --frames 40 --timeout 200 --size 1600x1000
    WORKING_DIRECTORY ${WORK}
    RESULT_VARIABLE rc OUTPUT_VARIABLE text ERROR_VARIABLE err TIMEOUT 260)
  file(WRITE ${WORK}/time_${time}.txt "${text}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "granmix-viewer at run.time = ${time} failed (${rc}):\n${text}\n${err}")
  endif()
  if(NOT text MATCHES "\npeak_rss_mb ([0-9]+)(\\.[0-9]+)?\n")
    message(FATAL_ERROR "no peak_rss_mb line at run.time = ${time}:\n${text}")
  endif()
  set(${out} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()

peak_rss_at(2000 short_mb)
peak_rss_at(100000 long_mb)
message(STATUS "peak resident memory: ${short_mb} MB at run.time = 2000, ${long_mb} MB at 100000")
# a process with a window, VTK and a 10,000-particle engine holds tens of MB at least
if(short_mb LESS 20 OR long_mb LESS 20)
  message(FATAL_ERROR "peak_rss_mb is implausibly small (${short_mb} and ${long_mb} MB)")
endif()
math(EXPR long_x2 "2 * ${long_mb}")
math(EXPR short_x3 "3 * ${short_mb}")
if(long_x2 GREATER short_x3)
  message(FATAL_ERROR "memory grows with run.time: ${long_mb} MB at 100000 against ${short_mb} MB at 2000 (more than 1.5x)")
endif()
