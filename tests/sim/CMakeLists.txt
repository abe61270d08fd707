# Command-line behaviour of teleop_sim: bad input exits non-zero with a message naming what is wrong.
set(SIM $<TARGET_FILE:teleop_sim>)
set(CFG ${PROJECT_SOURCE_DIR}/config/case1_sine.yaml)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
function(sim_cli_error name regex)
  add_test(NAME sim_cli.${name} COMMAND ${SIM} ${ARGN})
  set_tests_properties(sim_cli.${name} PROPERTIES WILL_FAIL FALSE PASS_REGULAR_EXPRESSION "${regex}" LABELS sim)
endfunction()
# Each class of config error: unknown key, wrong type, out of range, bound not containing its initial estimate.
sim_cli_error(unknown_key "run.durration_s" --config ${CFG} --set run.durration_s=5 --out ${OUT}/e1)
sim_cli_error(wrong_type "master.K1" --config ${CFG} --set master.K1=abc --out ${OUT}/e2)
sim_cli_error(negative_gain "slave.Kd" --config ${CFG} --set "slave.Kd=[-1,5]" --out ${OUT}/e3)
sim_cli_error(zr_nonpositive "slave.Z_r" --config ${CFG} --set slave.Z_r=0 --out ${OUT}/e4)
sim_cli_error(delay_min_gt_max "channel.forward" --config ${CFG} --set channel.forward.min_s=3 --out ${OUT}/e5)
sim_cli_error(rate_nonpositive "run.rate_hz" --config ${CFG} --set run.rate_hz=0 --out ${OUT}/e6)
sim_cli_error(bound_excludes_initial "estimator" --config ${CFG} --set "estimator.max=[20,40,10]" --out ${OUT}/e7)
sim_cli_error(missing_file "nonexistent.yaml" --config ${CMAKE_CURRENT_SOURCE_DIR}/nonexistent.yaml --out ${OUT}/e8)
# The exit status itself is non-zero for those (checked once more without a regex).
add_test(NAME sim_cli.config_error_exit_status COMMAND ${SIM} --config ${CFG} --set slave.Z_r=-1 --out ${OUT}/e9)
set_tests_properties(sim_cli.config_error_exit_status PROPERTIES WILL_FAIL TRUE LABELS sim)
# A short good run writes its three files, and the printed-sign run reports divergence with exit 3.
add_test(NAME sim_cli.short_run_writes_outputs
         COMMAND sh -c "${SIM} --config ${CFG} --duration 2 --set run.window_s=1 --quiet --out ${OUT}/ok && test -s ${OUT}/ok/telemetry.csv && test -s ${OUT}/ok/summary.json && test -s ${OUT}/ok/config.yaml")
set_tests_properties(sim_cli.short_run_writes_outputs PROPERTIES LABELS sim)
# The printed sign runs away and is stopped by the safety layer: exit 3, the fault in summary.json.
add_test(NAME sim_cli.printed_sign_reports_fault
         COMMAND sh -c "${SIM} --config ${CFG} --duration 5 --set run.window_s=1 --quiet --set master.adaptive_law=printed --out ${OUT}/div; test $? -eq 3 && grep -q '\"faulted\": true' ${OUT}/div/summary.json")
set_tests_properties(sim_cli.printed_sign_reports_fault PROPERTIES LABELS sim)
# A safe stop (joint-velocity limit) is not a divergence: the run goes to its end, holding, and exits 3.
add_test(NAME sim_cli.safe_stop_exits_3
         COMMAND sh -c "${SIM} --config ${CFG} --duration 2 --set run.window_s=1 --quiet --set safety.slave.qdot_max=0.001 --out ${OUT}/stop; test $? -eq 3 && grep -q '\"diverged\": false' ${OUT}/stop/summary.json && grep -q '\"t_end_s\": 2.0' ${OUT}/stop/summary.json")
set_tests_properties(sim_cli.safe_stop_exits_3 PROPERTIES LABELS sim)
# Closed-loop runs of each controller.type through ClosedLoopSim: every tests/sim/test_*.cpp, in one
# GoogleTest executable, sim_tests (label sim; tests/CMakeLists.txt), with the unit tests' helpers
# (tests/unit/closed_loop_run.hpp).
file(GLOB TELEOP_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
teleop_gtest_bundle(sim_tests sim FILES ${TELEOP_SIM_TESTS})
# Each comparison controller.type from the command line (wave on its plants of §6.1): a short run
# exits 0, writes its telemetry and reports no fault.
foreach(run wave:arm.model=linear hashemzadeh:controller.type=hashemzadeh tdpa:controller.type=tdpa)
  string(REPLACE ":" ";" parts ${run})
  list(GET parts 0 type)
  list(GET parts 1 extra)
  add_test(NAME sim_cli.${type}_short_run
           COMMAND sh -c "${SIM} --config ${CFG} --duration 2 --set run.window_s=1 --quiet --set controller.type=${type} --set ${extra} --out ${OUT}/${type} && test -s ${OUT}/${type}/telemetry.csv && grep -q '\"faulted\": false' ${OUT}/${type}/summary.json")
  set_tests_properties(sim_cli.${type}_short_run PROPERTIES LABELS sim)
endforeach()
