# How the tests that start real processes share this host under `ctest -j N`.
#
# The resource host_load (tests/ctest_resources.json; CTEST_RESOURCE_SPEC_FILE in the top
# CMakeLists.txt, so a plain `ctest` in the build folder uses it too) has 2 slots, the CPUs of the
# machine CI runs on. A test that declares it takes the CPUs it keeps busy:
#   teleop_shared_experiment: a run of the three processes on simulated arms (~0.4-0.5 of a CPU at
#     1 kHz; the plants advance in lockstep with their loops, so a late tick cannot change what
#     they compute) takes 1. Two such runs go side by side, or one beside a unit test.
#   teleop_busy_test: several pairs at once (nine processes and more), or a test that runs a
#     program per CPU, takes 2: no experiment runs beside it.
#   teleop_alone_test: RUN_SERIAL, nothing beside it. For the tests whose checks depend on the
#     host's timing: external arms (their plants do not wait for the loop), driver deadlines, a
#     stalled shaper over shared memory, the sockets' receive buffers, the tdpa restarts (how soon
#     the surviving end works again depends on the ticks at which samples arrive).
# The short unit tests declare nothing (ctest -j bounds them). Every experiment also locks its DDS
# domain ids (RESOURCE_LOCK dds_domain_<id>), so two tests on one domain never overlap; LOCKS adds
# other shared things (the network namespaces). A COST starts a long test early, beside the short
# ones, instead of last.

# teleop_shared_experiment(TEST DOMAINS id... [LOCKS name...])
function(teleop_shared_experiment test)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "DOMAINS;LOCKS")
  teleop_host_load_(${test} 1 "${arg_DOMAINS}" "${arg_LOCKS}")
endfunction()

# teleop_busy_test(TEST [COST seconds] [DOMAINS id...])
function(teleop_busy_test test)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "COST" "DOMAINS")
  teleop_host_load_(${test} 2 "${arg_DOMAINS}" "")
  if(arg_COST)
    set_tests_properties(${test} PROPERTIES COST ${arg_COST})
  endif()
endfunction()

# teleop_alone_test(TEST...)
function(teleop_alone_test)
  set_tests_properties(${ARGN} PROPERTIES RUN_SERIAL TRUE)
endfunction()

# TEST takes SLOTS of host_load and locks dds_domain_<id> for each of DOMAINS, and LOCKS.
function(teleop_host_load_ test slots domains locks)
  foreach(id ${domains})
    list(APPEND locks dds_domain_${id})
  endforeach()
  set_tests_properties(${test} PROPERTIES RESOURCE_GROUPS host_load:${slots})
  if(locks)
    set_tests_properties(${test} PROPERTIES RESOURCE_LOCK "${locks}")
  endif()
endfunction()
