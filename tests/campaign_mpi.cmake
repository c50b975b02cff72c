# `granmix campaign` under `mpirun -np 2` must give the same ensemble.h5 as
# the same campaign over threads, and both ranks must have done runs.
#
# Run by ctest:
#   cmake -DGRANMIX=<granmix> -DMPIEXEC=<mpirun> -DH5DIFF=<h5diff> -DWORK=<scratch dir>
#         -P campaign_mpi.cmake
cmake_minimum_required(VERSION 3.25)

foreach(var GRANMIX MPIEXEC H5DIFF WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "campaign_mpi.cmake: pass -D${var}=...")
  endif()
endforeach()

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
# 2 points x 4 replicas of a small vibrated mixture, about 0.1 s a run.
file(WRITE "${WORK}/c.toml" [=[
[system]
particles = 1500
number_density = 0.02
[run]
seed = 3
relax_time = 2
time = 60
[vacf]
waiting_times = [5, 10]
[profiles]
bins = 8
[ensemble]
replicas = 4
sweep = { "collisions.restitution" = [0.8, 0.9] }
]=])

function(check what rc out err)
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "${what}: exit status ${rc}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  message(STATUS "${what}: ok")
endfunction()

execute_process(
  COMMAND "${GRANMIX}" campaign c.toml -o threads --jobs 2 --quiet
  WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
check("threads" "${rc}" "${out}" "${err}")

execute_process(
  COMMAND "${MPIEXEC}" --allow-run-as-root --oversubscribe -np 2 "${GRANMIX}" campaign c.toml -o mpi --quiet
  WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
check("mpirun -np 2" "${rc}" "${out}" "${err}")
if(NOT out MATCHES "on 2 MPI ranks")
  message(FATAL_ERROR "the campaign did not run over 2 MPI ranks:\n${out}\n${err}")
endif()
foreach(r 0 1)
  if(NOT out MATCHES "done in [^\n]* on rank ${r}")
    message(FATAL_ERROR "rank ${r} did no run:\n${out}")
  endif()
endforeach()

execute_process(
  COMMAND "${H5DIFF}" threads/ensemble.h5 mpi/ensemble.h5
  WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "ensemble.h5 differs between threads and MPI:\n${out}\n${err}")
endif()
message(STATUS "threads and MPI give the same ensemble.h5")
