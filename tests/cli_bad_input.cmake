# Bad input on the command line, as a user meets it: `granmix run` must exit
# with status 2, print "granmix: error: ..." naming the offending key (or
# path) on stderr, never crash or hang, and leave no output file.
#
# Run by ctest:
#   cmake -DGRANMIX=<granmix binary> -DASSETS=<assets dir> -DWORK=<scratch dir>
#         -P cli_bad_input.cmake
cmake_minimum_required(VERSION 3.25)

foreach(var GRANMIX ASSETS WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "cli_bad_input.cmake: pass -D${var}=...")
  endif()
endforeach()
if(NOT EXISTS "${GRANMIX}")
  message(FATAL_ERROR "granmix binary not found: ${GRANMIX}")
endif()

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

set(failures "")

# run_case(NAME <name> EXPECT <substring>... ARGS <arguments after `run`>...)
# Each EXPECT substring must appear in stderr.
function(run_case)
  cmake_parse_arguments(C "" "NAME" "EXPECT;ARGS" ${ARGN})
  execute_process(
    COMMAND "${GRANMIX}" run ${C_ARGS} --quiet
    WORKING_DIRECTORY "${WORK}"
    RESULT_VARIABLE rc
    OUTPUT_VARIABLE out
    ERROR_VARIABLE err
    TIMEOUT 60)
  set(problems "")
  if(NOT rc STREQUAL "2")
    list(APPEND problems "exit status '${rc}', expected 2")
  endif()
  if(NOT err MATCHES "granmix: error: ")
    list(APPEND problems "stderr lacks 'granmix: error: '")
  endif()
  foreach(s IN LISTS C_EXPECT)
    string(FIND "${err}" "${s}" at)
    if(at EQUAL -1)
      list(APPEND problems "stderr does not mention '${s}'")
    endif()
  endforeach()
  file(GLOB left "${WORK}/x.h5" "${WORK}/x.h5.*" "${WORK}/nonexistent_dir")
  if(left)
    list(APPEND problems "left behind: ${left}")
    file(REMOVE_RECURSE ${left})
  endif()
  if(problems)
    string(REPLACE ";" "\n    " p "${problems}")
    message(STATUS "FAIL ${C_NAME}:\n    ${p}\n  stderr was:\n${err}")
    set(failures "${failures};${C_NAME}" PARENT_SCOPE)
  else()
    string(STRIP "${err}" first)
    message(STATUS "ok   ${C_NAME}: ${first}")
  endif()
endfunction()

# bad_config(<name> <config text> <expected substring>... [SET <k=v>...])
# Writes WORK/<name>.toml and runs it with -o WORK/x.h5.
function(bad_config name text)
  cmake_parse_arguments(B "" "" "SET" ${ARGN})
  set(cfg "${WORK}/${name}.toml")
  file(WRITE "${cfg}" "${text}")
  set(args "${cfg}" -o "${WORK}/x.h5")
  foreach(kv IN LISTS B_SET)
    list(APPEND args --set "${kv}")
  endforeach()
  run_case(NAME ${name} EXPECT ${B_UNPARSED_ARGUMENTS} ARGS ${args})
  set(failures "${failures}" PARENT_SCOPE)
endfunction()

bad_config(unknown_key [=[
[system]
particles = 100
partcles = 5
]=] "system.partcles" "unknown_key.toml:3")

bad_config(unknown_section [=[
[sytem]
particles = 100
]=] "sytem")

bad_config(zero_particles [=[
[system]
particles = 0
]=] "system.particles")

bad_config(bad_fractions [=[
[[species]]
name = "A"
mass = 1.0
fraction = 0.5
[[species]]
name = "B"
mass = 0.1
fraction = 0.4
]=] "fractions")

bad_config(restitution_above_one [=[
[collisions]
restitution = 1.2
]=] "collisions.restitution")

# Rough spheres and viscoelastic restitution.
bad_config(tangential_restitution_above_one [=[
[collisions]
tangential_restitution = 1.5
]=] "collisions.tangential_restitution must be in [-1, 1] (got 1.5)")

bad_config(tangential_restitution_matrix_entry [=[
[collisions]
tangential_restitution = [[0.5, -1.2], [-1.2, 0.0]]
]=] "collisions.tangential_restitution[0][1] must be in [-1, 1] (got -1.2)")

bad_config(plate_tangential_restitution [=[
[base]
tangential_restitution = [0.2, 2.0]
]=] "base.tangential_restitution[1] must be in [-1, 1] (got 2)")

bad_config(lid_tangential_restitution [=[
[lid]
tangential_restitution = -3
]=] "lid.tangential_restitution must be in [-1, 1] (got -3)")

bad_config(negative_viscoelastic_delta [=[
[collisions]
restitution_model = "viscoelastic"
viscoelastic_delta = -0.1
]=] "collisions.viscoelastic_delta must be zero or positive (got -0.1)")

bad_config(unknown_restitution_model [=[
[collisions]
restitution_model = "hertzian"
]=] "collisions.restitution_model must be \"constant\" or \"viscoelastic\"")

bad_config(inertia_above_two_thirds [=[
[[species]]
mass = 1.0
inertia = 0.7
]=] "species[0].inertia must be in (0, 2/3")

bad_config(inertia_zero [=[
[[species]]
mass = 1.0
inertia = 0
]=] "species[0].inertia must be in (0, 2/3")

bad_config(set_bad_tangential_restitution [=[
[system]
particles = 100
]=] "collisions.tangential_restitution" SET "collisions.tangential_restitution=-1.01")

bad_config(nonpositive_mass [=[
[[species]]
mass = 1.0
fraction = 0.5
[[species]]
mass = 0.0
fraction = 0.5
]=] "species[1].mass")

bad_config(wrong_type [=[
[run]
seed = "seven"
]=] "run.seed")

bad_config(waiting_time_beyond_run [=[
[run]
time = 100
[vacf]
waiting_times = [10, 1200]
]=] "vacf.waiting_times")

bad_config(too_dense [=[
[system]
number_density = 2.0
]=] "system.number_density")

bad_config(syntax_error [=[
[system
particles = 100
]=] "syntax")

bad_config(set_unknown_key [=[
[system]
particles = 100
]=] "system.partcles" SET "system.partcles=5")

bad_config(set_bad_value [=[
[system]
particles = 100
]=] "collisions.restitution" SET "collisions.restitution=1.5")

run_case(NAME missing_config EXPECT "does_not_exist.toml"
         ARGS "${WORK}/does_not_exist.toml" -o "${WORK}/x.h5")

# Digits TOML cannot hold: an integer too large, said so (it said "got string").
run_case(NAME seed_too_large EXPECT "run.seed must be an integer from" "(got 18446744073709551615)"
         ARGS "${ASSETS}/quick.toml" -o "${WORK}/x.h5" --set run.seed=18446744073709551615)
# An infinite density: not "must be positive (got inf)".
run_case(NAME density_infinite EXPECT "system.number_density must be a finite positive number (got inf)"
         ARGS "${ASSETS}/quick.toml" -o "${WORK}/x.h5" --set system.number_density=inf)

# A valid, large config with an output that cannot be written: this must fail
# before simulating (the 500,000-particle paper run would otherwise take
# hours and hit the timeout).
run_case(NAME unwritable_output EXPECT "nonexistent_dir"
         ARGS "${ASSETS}/paper.toml" -o "nonexistent_dir/x.h5")

# An empty config (0 bytes, or blank space only) is refused, not run as the
# built-in defaults without a word.
bad_config(empty_config "" "is empty (0 bytes)" "a line [system] alone to run the built-in defaults")
bad_config(blank_config "  \n\n" "is empty (blank space only)")

# An output in the kernel's /proc: named as such, not "No such file or directory".
run_case(NAME output_in_proc EXPECT "directory '/proc' is in the kernel's proc file system"
         ARGS "${ASSETS}/quick.toml" -o /proc/o.h5)

# The output named as the config itself: refused, the config left as it was.
file(WRITE "${WORK}/self.toml" "[system]\nparticles = 100\n")
run_case(NAME output_is_the_config EXPECT "it is the config file itself"
         ARGS "${WORK}/self.toml" -o "${WORK}/self.toml")
file(READ "${WORK}/self.toml" self_text)
if(NOT self_text STREQUAL "[system]\nparticles = 100\n")
  message(STATUS "FAIL output_is_the_config: the config was overwritten")
  list(APPEND failures output_is_the_config)
endif()

# An unknown command: named, with the commands there are.
execute_process(COMMAND "${GRANMIX}" runn RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc STREQUAL "2" OR NOT err MATCHES "unknown command 'runn' \\(the commands: run, bench")
  message(STATUS "FAIL unknown_command: exit status '${rc}':\n${err}")
  list(APPEND failures unknown_command)
endif()

if(failures)
  string(REPLACE ";" " " names "${failures}")
  message(FATAL_ERROR "cli_bad_input: failed cases:${names}")
endif()
message(STATUS "cli_bad_input: all cases passed")
