# The live viewer under Xvfb with Mesa's software OpenGL: run the scripted
# mode on a small config, then check the screenshot (viewer_screenshot_check).
# Inputs: -DVIEWER= -DCHECKER= -DXVFB_RUN= -DCONFIG= -DWORK=, and optionally
# -DARGS= (more viewer options, ;-separated) and -DPLOTS= (more plots that
# must show data, ;-separated).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(ENV{LIBGL_ALWAYS_SOFTWARE} 1)
set(shot ${WORK}/viewer.png)
execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1600x1000x24"
          ${VIEWER} ${CONFIG} --frames 30 --min-tau 25 --timeout 240
          --camera front --size 1600x1000 --screenshot ${shot} ${ARGS}
  WORKING_DIRECTORY ${WORK}
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err
  TIMEOUT 300)
file(WRITE ${WORK}/viewer_stdout.txt "${out}")
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "granmix-viewer failed (${rc}):\n${err}")
endif()
if(NOT EXISTS ${shot})
  message(FATAL_ERROR "no screenshot written:\n${err}")
endif()
execute_process(COMMAND ${CHECKER} ${shot} ${WORK}/viewer_stdout.txt ${PLOTS}
  RESULT_VARIABLE rc OUTPUT_VARIABLE check ERROR_VARIABLE check_err)
message("${check}${check_err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the screenshot ${shot} does not show what it should")
endif()
