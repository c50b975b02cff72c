# `granmix run` when the disk fills up while the output is written (a file
# size limit stands in for the full disk): a message naming the output, exit
# status 1, no crash at exit, and no file left that looks like output.
#
# Run by ctest:
#   cmake -DGRANMIX=<granmix binary> -DASSETS=<assets dir> -DWORK=<scratch dir> -P cli_full_disk.cmake
cmake_minimum_required(VERSION 3.25)

foreach(var GRANMIX ASSETS WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "cli_full_disk.cmake: pass -D${var}=...")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

# 64 blocks of 512 bytes; SIGXFSZ ignored so that writes fail with EFBIG
set(cmd "ulimit -f 64; trap '' XFSZ; exec '${GRANMIX}' run '${ASSETS}/quick.toml' -o out.h5 --quiet \
--set system.particles=200 --set run.time=5 --set run.relax_time=1 --set 'vacf.waiting_times=[1]' \
--set run.snapshot_interval=1")
execute_process(COMMAND sh -c "${cmd}" WORKING_DIRECTORY "${WORK}"
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT status STREQUAL "1")
  message(FATAL_ERROR "exit status '${status}', expected 1:\n${err}")
endif()
if(NOT err MATCHES "granmix: error: cannot write output 'out.h5'")
  message(FATAL_ERROR "no message naming the output:\n${err}")
endif()
file(GLOB left "${WORK}/out.h5*")
if(left)
  message(FATAL_ERROR "left behind: ${left}")
endif()
message(STATUS "full disk: exit 1, named, nothing left")
