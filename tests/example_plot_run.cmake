# docs/examples/plot_run.py, as a user runs it: on a small run's file it
# must exit 0 and write a PNG of its three panels.
#   cmake -DGRANMIX=<granmix> -DPYTHON=/usr/bin/python3 -DSOURCE=<source dir> -DWORK=<scratch> -P example_plot_run.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
execute_process(COMMAND "${GRANMIX}" run "${SOURCE}/assets/quick.toml" -o "${WORK}/run.h5" -q
                        --set system.particles=2000 --set run.relax_time=2 --set run.time=30
                        --set "vacf.waiting_times=[5, 10]"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "granmix run failed (${rc}): ${err}")
endif()
execute_process(COMMAND "${PYTHON}" "${SOURCE}/docs/examples/plot_run.py" "${WORK}/run.h5" "${WORK}/plot.png"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot_run.py failed (${rc}):\n${out}${err}")
endif()
file(SIZE "${WORK}/plot.png" bytes)
file(READ "${WORK}/plot.png" magic LIMIT 8 HEX)
if(NOT magic STREQUAL "89504e470d0a1a0a" OR bytes LESS 20000)
  message(FATAL_ERROR "plot_run.py wrote no PNG of its panels (${bytes} bytes)")
endif()
if(NOT out MATCHES "2 waiting times, species A, B")
  message(FATAL_ERROR "plot_run.py said: ${out}")
endif()
message(STATUS "${out}")
