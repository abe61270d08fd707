# End-to-end tests of the distributed runtime (launch_scripts/run.sh with the real binaries of
# this build tree; checks in e2e_run.py, which states the bounds and why). Each takes ~10-40 s of
# wall time. How they share the host under ctest -j (two experiments on simulated arms side by side;
# those whose checks depend on the host's timing alone): tests/cmake/host_sharing.cmake. Private DDS
# domains 211-213.
if(NOT (TARGET master_node AND TARGET slave_node AND TARGET channel_shaper AND TARGET merge_summaries
        AND TARGET fake_arm_driver AND TARGET teleop_sim))
  return()
endif()
get_filename_component(TELEOP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(E2E_PY /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e_run.py)
set(E2E_RUNS ${CMAKE_CURRENT_BINARY_DIR}/runs)

add_test(NAME e2e_runtime_simulated_arms
         COMMAND ${E2E_PY} runtime --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR} --out ${E2E_RUNS}/simulated
                 --domain 211 --arm simulated --plot)
set_tests_properties(e2e_runtime_simulated_arms PROPERTIES LABELS e2e TIMEOUT 120
                     FIXTURES_SETUP e2e_simulated_run)
teleop_shared_experiment(e2e_runtime_simulated_arms DOMAINS 211)

add_test(NAME e2e_runtime_external_arms
         COMMAND ${E2E_PY} runtime --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR} --out ${E2E_RUNS}/external
                 --domain 212 --arm external)
set_tests_properties(e2e_runtime_external_arms PROPERTIES LABELS e2e TIMEOUT 120)
teleop_alone_test(e2e_runtime_external_arms)  # external arms: the plants do not wait for the loop

# The simulator on the same config, against the same bounds and against the run above.
add_test(NAME e2e_sim_matches_runtime
         COMMAND ${E2E_PY} sim --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR} --out ${E2E_RUNS}/sim
                 --runtime-dir ${E2E_RUNS}/simulated)
set_tests_properties(e2e_sim_matches_runtime PROPERTIES LABELS e2e TIMEOUT 60
                     FIXTURES_REQUIRED e2e_simulated_run)

add_test(NAME e2e_bad_config_names_the_key
         COMMAND ${E2E_PY} badconfig --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR} --out ${E2E_RUNS}/badconfig)
set_tests_properties(e2e_bad_config_names_the_key PROPERTIES LABELS e2e TIMEOUT 60)

# SIGTERM to run.sh mid-run: all processes stop cleanly, summaries are still written and merged.
add_test(NAME e2e_sigterm_stops_cleanly
         COMMAND ${E2E_PY} interrupt --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR} --out ${E2E_RUNS}/interrupt
                 --domain 213)
set_tests_properties(e2e_sigterm_stops_cleanly PROPERTIES LABELS e2e TIMEOUT 90)
teleop_shared_experiment(e2e_sigterm_stops_cleanly DOMAINS 213)

# A GoogleTest program that starts one real binary (`program`, passed as the define `<DEFINE>`).
# teleop_program_test(TEST SOURCE PROGRAM DEFINE DOMAIN [ALONE]): ALONE where the checks time the program.
function(teleop_program_test test_name source program define domain)
  get_filename_component(exe ${source} NAME_WE)
  add_executable(${exe} ${source})
  target_link_libraries(${exe} PRIVATE teleop_node GTest::gtest_main)
  target_compile_definitions(${exe} PRIVATE ${define}="$<TARGET_FILE:${program}>"
                             TELEOP_SOURCE_DIR="${TELEOP_ROOT}" TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(${exe} ${program})
  add_test(NAME ${test_name} COMMAND ${exe})
  set_tests_properties(${test_name} PROPERTIES LABELS e2e TIMEOUT 60
                       ENVIRONMENT CYCLONEDDS_URI=file://${TELEOP_ROOT}/config/cyclonedds/loopback.xml)
  if("ALONE" IN_LIST ARGN)
    teleop_alone_test(${test_name})
  else()
    teleop_shared_experiment(${test_name} DOMAINS ${domain})
  endif()
endfunction()

# A real master_node against a test program in the shaper's place (domain 214): invalid inputs
# (also theta_ext outside the estimator's box) are dropped, counted by kind and logged as a burst,
# valid ones are used; with tdpa, a falling E_s^in is refused unless its stream's end marker came between.
teleop_program_test(e2e_master_node_input_validation test_e2e_node_inputs.cpp master_node MASTER_NODE_EXE 214)

# A real slave_node against a test program in the shaper's place (domain 221): implausible q_m,
# repeated or older seqs and a second writer's samples are dropped by reason and never used.
teleop_program_test(e2e_slave_node_wire_checks test_e2e_slave_inputs.cpp slave_node SLAVE_NODE_EXE 221)

# fake_arm_driver against a test program in the node's place (domain 222): the deadline's safe
# action within 20 periods, release of a gone node's writer, refusal of an out-of-range command.
teleop_program_test(e2e_driver_deadline test_e2e_driver_deadline.cpp fake_arm_driver FAKE_ARM_DRIVER_EXE 222 ALONE)

# fake_arm_driver for the 7-joint Panda (issue 8) against a test program in the node's place
# (domain 218): 7-joint states, the config's own plant under the commanded torque, a 2- and a
# 17-joint command refused as wrong_count.
teleop_program_test(e2e_driver_seven_joints test_e2e_driver_seven_joints.cpp fake_arm_driver FAKE_ARM_DRIVER_EXE 218 ALONE)

# examples/minimal_arm_driver, the plain-C driver a lab copies, against a real master_node and
# slave_node --arm external and against this test in the node's place (domain 233, so CYCLONEDDS_URI appends
# config/cyclonedds/high_domains.xml): the node's whole run without a fault, the commands finite and
# within tau_max, the safe action at the node's exit and within the deadline of a kill -9 (before the
# lease could tell), bad commands refused, old ones dropped; with --safe-action zero_torque, the torque
# it applies (recovered from its stand-in plant's states) exactly zero in every safe action.
if(TARGET minimal_arm_driver)
  add_executable(test_e2e_minimal_arm_driver test_e2e_minimal_arm_driver.cpp)
  target_link_libraries(test_e2e_minimal_arm_driver PRIVATE teleop_node GTest::gtest_main)
  target_compile_definitions(test_e2e_minimal_arm_driver PRIVATE
                             MINIMAL_ARM_DRIVER_EXE="$<TARGET_FILE:minimal_arm_driver>" MASTER_NODE_EXE="$<TARGET_FILE:master_node>"
                             SLAVE_NODE_EXE="$<TARGET_FILE:slave_node>"
                             TELEOP_SOURCE_DIR="${TELEOP_ROOT}" TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(test_e2e_minimal_arm_driver minimal_arm_driver master_node slave_node)
  add_test(NAME e2e_minimal_arm_driver COMMAND test_e2e_minimal_arm_driver)
  set_tests_properties(e2e_minimal_arm_driver PROPERTIES LABELS e2e TIMEOUT 90
                       ENVIRONMENT "CYCLONEDDS_URI=file://${TELEOP_ROOT}/config/cyclonedds/loopback.xml,file://${TELEOP_ROOT}/config/cyclonedds/high_domains.xml")
  teleop_alone_test(e2e_minimal_arm_driver)  # the driver's deadline after a kill -9, external arms
endif()

# Faults (issue 6 §2, §4; e2e_faults.py states the bounds and why): kill -9 of master_node (the
# slave plays out the in-flight samples, then "ended"), kill -9 of the shaper and a --join
# restart, kill -9 of slave_node and a --join restart, the same of master_node, SIGSTOP of the shaper
# for 3 s ("channel_lost", then "live"). Domains 227-230 and 215. tdpa_restart, tdpa_slave_restart:
# the same restarts with controller.type tdpa under varying delays, the energy of each end of the
# channel recovered from every tick's telemetry (the survivor's end works again within 2 s, the
# joining slave gives out no more than the master put in since its join); domain 219, ~22 s each.
# master_fault, slave_fault: a safe stop mid-run ends that node's stream (END_OF_STREAM in-band),
# the peer holds (slave) or keeps the last estimate (master) from the marker on; domain 219, ~12 s.
set(E2E_FAULTS_PY /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e_faults.py)
# realtime_step: the host's realtime clock ramped and stepped under all three processes
# (realtime_skew.c, an LD_PRELOAD shim), domain 210.
add_library(realtime_skew MODULE realtime_skew.c)
target_link_libraries(realtime_skew PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(realtime_skew PROPERTIES PREFIX "lib")
foreach(scenario_domain master_kill:227 shaper_restart:228 shaper_stop:229 slave_restart:230 master_restart:215
                        realtime_step:210 tdpa_restart:219 tdpa_slave_restart:219 master_fault:219 slave_fault:219)
  string(REPLACE ":" ";" sd ${scenario_domain})
  list(GET sd 0 scenario)
  list(GET sd 1 domain)
  add_test(NAME e2e_fault_${scenario}
           COMMAND ${E2E_FAULTS_PY} ${scenario} --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR}
                   --out ${E2E_RUNS}/faults --domain ${domain})
  set_tests_properties(e2e_fault_${scenario} PROPERTIES LABELS e2e TIMEOUT 90)
  if(scenario MATCHES "^tdpa_")
    # Alone: how soon the surviving end works again depends on the energy each received sample
    # carries, so on the ticks at which samples arrive. Beside another experiment (CI, stop 30):
    # the master end after 4.4 s against the bound of 2 s (alone, 7 runs: 0.07-0.36 s).
    teleop_alone_test(e2e_fault_${scenario})
  else()
    teleop_shared_experiment(e2e_fault_${scenario} DOMAINS ${domain})
  endif()
endforeach()

# Multi-host launch (e2e_hosts.py states the checks): run_hosts.sh across three network namespaces
# (skipped, with the reason, where they cannot be created: not root, no CAP_NET_ADMIN), domain 207;
# nodes waiting past --match-timeout for a shaper that starts late, via the start scripts, domain 208.
set(E2E_HOSTS_PY /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e_hosts.py)
add_test(NAME e2e_run_hosts_netns
         COMMAND ${E2E_HOSTS_PY} netns --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR} --out ${E2E_RUNS}/hosts
                 --domain 207)
set_tests_properties(e2e_run_hosts_netns PROPERTIES LABELS e2e TIMEOUT 240 SKIP_RETURN_CODE 77)
teleop_shared_experiment(e2e_run_hosts_netns DOMAINS 207 LOCKS network_namespaces)
add_test(NAME e2e_start_scripts_late_shaper
         COMMAND ${E2E_HOSTS_PY} late_shaper --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR}
                 --out ${E2E_RUNS}/late_shaper --domain 208)
set_tests_properties(e2e_start_scripts_late_shaper PROPERTIES LABELS e2e TIMEOUT 60)
teleop_shared_experiment(e2e_start_scripts_late_shaper DOMAINS 208)
# The comparison controllers through the runtime (issue 7; e2e_controllers.py states the bounds):
# run.sh for 8 s per non-arc controller.type against teleop_sim on the same config. A type this
# build has no controller for is skipped (exit 77). Domains 203-205.
set(E2E_CONTROLLERS_PY /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e_controllers.py)
foreach(type_domain wave:203 hashemzadeh:204 tdpa:205)
  string(REPLACE ":" ";" td ${type_domain})
  list(GET td 0 type)
  list(GET td 1 domain)
  add_test(NAME e2e_controller_${type}
           COMMAND ${E2E_CONTROLLERS_PY} ${type} --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR}
                   --out ${E2E_RUNS}/controller_${type} --domain ${domain})
  set_tests_properties(e2e_controller_${type} PROPERTIES LABELS e2e TIMEOUT 90 SKIP_RETURN_CODE 77)
  teleop_shared_experiment(e2e_controller_${type} DOMAINS ${domain})
endforeach()
# A pairs list (issue 9 "Many pairs"; e2e_pairs.py states the checks): run.sh with three pairs of
# different seeds and delays, each against teleop_sim on its expanded config (domain 206); bad
# pairs lists refused before any process starts (no DDS process: domain 209 too).
set(E2E_PAIRS_PY /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e_pairs.py)
add_test(NAME e2e_pairs_run
         COMMAND ${E2E_PAIRS_PY} run --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR} --out ${E2E_RUNS}/pairs
                 --domain 206)
set_tests_properties(e2e_pairs_run PROPERTIES LABELS e2e TIMEOUT 120)
teleop_busy_test(e2e_pairs_run COST 15 DOMAINS 206)  # three pairs: nine processes, no other experiment beside
# run_hosts.sh with the pairs of config/pairs/three_pairs.yaml on three "hosts" that are this machine
# (reach env, loopback), one pair placed by the hosts file (domain 209).
add_test(NAME e2e_pairs_run_hosts
         COMMAND ${E2E_PAIRS_PY} hosts --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR} --out ${E2E_RUNS}/pairs_hosts
                 --domain 209)
set_tests_properties(e2e_pairs_run_hosts PROPERTIES LABELS e2e TIMEOUT 120)
teleop_busy_test(e2e_pairs_run_hosts COST 27 DOMAINS 209)
add_test(NAME e2e_pairs_refused
         COMMAND ${E2E_PAIRS_PY} refuse --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR}
                 --out ${E2E_RUNS}/pairs_refused --domain 209)
set_tests_properties(e2e_pairs_refused PROPERTIES LABELS e2e TIMEOUT 60)
# The launchers' options together (issue 9; e2e_options.py states the checks; README "What works
# with what"): run.sh with two pairs and --shm (all four hops of each pair on shared memory; skipped
# without iox-roudi), with --arm external and with --secure (domain 223 / 225 / 225); run_hosts.sh with --arm external and
# --secure on three loopback "hosts", and --shm refused (domain 223 again: RUN_SERIAL, one at a time).
set(E2E_OPTIONS_PY /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e_options.py)
add_test(NAME e2e_pairs_shm
         COMMAND ${E2E_OPTIONS_PY} pairs_shm --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR}
                 --out ${E2E_RUNS}/pairs_shm --domain 223)
set_tests_properties(e2e_pairs_shm PROPERTIES LABELS e2e TIMEOUT 90 SKIP_RETURN_CODE 77)
teleop_alone_test(e2e_pairs_shm)  # RouDi, one per host
add_test(NAME e2e_pairs_external_arms
         COMMAND ${E2E_OPTIONS_PY} pairs_external --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR}
                 --out ${E2E_RUNS}/pairs_external --domain 225)
set_tests_properties(e2e_pairs_external_arms PROPERTIES LABELS e2e TIMEOUT 90)
teleop_alone_test(e2e_pairs_external_arms)
add_test(NAME e2e_pairs_secure
         COMMAND ${E2E_OPTIONS_PY} pairs_secure --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR}
                 --out ${E2E_RUNS}/pairs_secure --domain 225)
set_tests_properties(e2e_pairs_secure PROPERTIES LABELS e2e TIMEOUT 90)
teleop_busy_test(e2e_pairs_secure COST 13 DOMAINS 225)
add_test(NAME e2e_run_hosts_external_secure
         COMMAND ${E2E_OPTIONS_PY} hosts_external --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR}
                 --out ${E2E_RUNS}/hosts_external --domain 223)
set_tests_properties(e2e_run_hosts_external_secure PROPERTIES LABELS e2e TIMEOUT 120)
teleop_alone_test(e2e_run_hosts_external_secure)

# The 7-joint Panda through the runtime (issue 8; e2e_panda.py states the bounds and why): run.sh on
# config/panda_sine.yaml for 20 s under its 0-2 s delays, then teleop_sim on the same config:
# exit codes, counts, no safe stop, e_ps RMS per joint < A w T_max, runtime ~ simulator. Domain 217.
add_test(NAME e2e_panda_runtime
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e_panda.py --repo ${TELEOP_ROOT} --build ${CMAKE_BINARY_DIR}
                 --out ${CMAKE_CURRENT_BINARY_DIR}/runs/panda --domain 217)
set_tests_properties(e2e_panda_runtime PROPERTIES LABELS e2e TIMEOUT 120)
teleop_shared_experiment(e2e_panda_runtime DOMAINS 217)
