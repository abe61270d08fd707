# Bad input to every program is refused with the exit status of teleop/exit_codes.hpp (0 ok,
# 1 usage or config, 2 I/O, 3 fault, 4 peer or DDS) and a message naming what is wrong.
# None of these starts a DDS participant except cli.shaper.dds_error (domain 231, this
# suite's own).
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(CFG ${PROJECT_SOURCE_DIR}/config/case1_sine.yaml)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/out)

# cli_test(NAME LABEL CODE REGEX COMMAND...)
function(cli_test name label code regex)
  add_test(NAME cli.${name} COMMAND ${EXPECT} ${code} "${regex}" ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS ${label} TIMEOUT 90)
endfunction()

# ---- teleop_sim
set(SIM $<TARGET_FILE:teleop_sim>)
cli_test(sim.help sim 0 "--duration" ${SIM} --help)
cli_test(sim.unknown_option sim 1 "^teleop_sim: usage error: .*--bogus" ${SIM} --config ${CFG} --out ${OUT}/s --bogus)
cli_test(sim.missing_out sim 1 "teleop_sim: usage error: --out is required" ${SIM} --config ${CFG})
cli_test(sim.duration_nan sim 1 "teleop_sim: usage error: --duration: must be a finite number in \\(0, 1e\\+06\\] \\(got 'nan'\\)"
         ${SIM} --config ${CFG} --duration nan --out ${OUT}/s)
cli_test(sim.duration_huge sim 1 "--duration: must be a finite number in \\(0, 1e\\+06\\] \\(got '1e300'\\)"
         ${SIM} --config ${CFG} --duration 1e300 --out ${OUT}/s)
cli_test(sim.duration_text sim 1 "--duration: must be a finite number" ${SIM} --config ${CFG} --duration 5s --out ${OUT}/s)
cli_test(sim.seed_negative sim 1 "--seed: must be a decimal integer in \\[0, 18446744073709551615\\] \\(got '-1'\\)"
         ${SIM} --config ${CFG} --seed -1 --out ${OUT}/s)
cli_test(sim.seed_above_64_bits sim 1 "--seed: must be a decimal integer .*got '18446744073709551616'"
         ${SIM} --config ${CFG} --seed 18446744073709551616 --out ${OUT}/s)
# The full uint64 range reaches the run unchanged (it was clamped to 2^63 - 1).
cli_test(sim.seed_full_range sim 0 "\"seed\": 18446744073709551615"
         sh -c "${SIM} --config ${CFG} --duration 0.5 --set run.window_s=0.5 --quiet --seed 18446744073709551615 --out ${OUT}/seed >/dev/null && cat ${OUT}/seed/summary.json")
cli_test(sim.rate_below_one sim 1 "teleop_sim: config error: .*run.rate_hz: must be in \\[1, 100000\\] \\(got 0.5\\)"
         ${SIM} --config ${CFG} --set run.rate_hz=0.5 --out ${OUT}/s)
cli_test(sim.rate_huge sim 1 "run.rate_hz: must be in \\[1, 100000\\]" ${SIM} --config ${CFG} --set run.rate_hz=1e12 --out ${OUT}/s)
cli_test(sim.delay_over_memory_cap sim 1 "channel.forward.max_s: .*more than the memory cap"
         ${SIM} --config ${CFG} --set channel.forward.max_s=1e9 --out ${OUT}/s)
cli_test(sim.window_longer_than_run sim 1 "run.window_s: must be <= run.duration_s \\(got 20 > 2\\)"
         ${SIM} --config ${CFG} --duration 2 --out ${OUT}/s)
# What the loops would round is refused (audit 7-9): the ticks and the logging decimation are whole numbers.
cli_test(sim.duration_not_whole_periods sim 1
         "teleop_sim: config error: .*run.duration_s: must be a whole number of periods: run.duration_s \\* run.rate_hz = 1.2345 \\* 1000 = 1234.5 ticks \\(from --set run.duration_s=1.2345\\)"
         ${SIM} --config ${CFG} --duration 1.2345 --set run.window_s=1 --out ${OUT}/s)
cli_test(sim.duration_below_one_period sim 1 "run.duration_s: must be at least one period 1/run.rate_hz = 0.001 s \\(got 0.0004\\)"
         ${SIM} --config ${CFG} --duration 0.0004 --set run.window_s=0.0001 --out ${OUT}/s)
cli_test(sim.window_below_one_period sim 1 "run.window_s: must be at least one period 1/run.rate_hz = 0.001 s, else the summary's final window holds no tick \\(got 0.0005\\)"
         ${SIM} --config ${CFG} --duration 1 --set run.window_s=0.0005 --out ${OUT}/s)
cli_test(sim.telemetry_not_dividing sim 1 "run.telemetry_rate_hz: must divide run.rate_hz: run.rate_hz / run.telemetry_rate_hz = 1000 / 700 = 1.4285"
         ${SIM} --config ${CFG} --set run.telemetry_rate_hz=700 --out ${OUT}/s)
# An option and a --set of its key: refused, not one of them dropped (audit 15); a section's map value counts.
cli_test(sim.duration_and_set sim 1
         "^teleop_sim: usage error: --duration and --set run.duration_s=5 both set run.duration_s; give one of them"
         ${SIM} --config ${CFG} --set run.duration_s=5 --set run.window_s=0.5 --duration 1 --out ${OUT}/s)
cli_test(sim.duration_and_run_map sim 1 "usage error: --duration and --set run=\\{duration_s: 5\\} both set run.duration_s"
         ${SIM} --config ${CFG} "--set=run={duration_s: 5}" --duration 1 --out ${OUT}/s)
cli_test(sim.seed_and_set sim 1 "^teleop_sim: usage error: --seed and --set run.seed=3 both set run.seed"
         ${SIM} --config ${CFG} --set run.seed=3 --seed 4 --out ${OUT}/s)
cli_test(sim.two_documents sim 1 "two_documents.yaml:3: holds more than one YAML document"
         ${SIM} --config ${DATA}/two_documents.yaml --out ${OUT}/s)
cli_test(sim.comments_only sim 1 "comments_only.yaml: is empty" ${SIM} --config ${DATA}/comments_only.yaml --out ${OUT}/s)
cli_test(sim.duplicate_key sim 1 "duplicate_key.yaml:1: run.seed: duplicate key"
         ${SIM} --config ${DATA}/duplicate_key.yaml --out ${OUT}/s)
# Lists are sized by the arm (n joints, P parameters): a wrong length names the key, the length and n.
cli_test(sim.set_list_wrong_length sim 1 "teleop_sim: config error: .*master.K1: .*expected a list of 2 numbers \\(per joint, n = 2 for this arm\\) or one number, got a list of 3"
         ${SIM} --config ${CFG} --set master.K1=[1,2,3] --out ${OUT}/s)
cli_test(sim.three_joints_two_link_lists sim 1 "teleop_sim: config error: .*expected a list of 3 numbers \\(per joint, n = 3 for this arm\\)"
         ${SIM} --config ${CFG} --set arm.model=linear --set arm.J=[4,3,2] --set controller.type=wave --out ${OUT}/s)
cli_test(sim.unwritable_out sim 2 "teleop_sim: cannot create output folder" ${SIM} --config ${CFG} --out /proc/teleop_cli_test)
# The simulator's load path (common/CMakeLists.txt, TELEOP_LEAN_STARTUP; sim/CMakeLists.txt): a static
# PIE (no shared object, no loader) where the toolchain links one, else libm, libc and the loader (no
# libstdc++.so, urdfdom, console_bridge, tinyxml, libyaml-cpp.so); a URDF arm execs teleop_sim_urdf,
# whose output and messages are teleop_sim's.
if(TELEOP_SIM_STATIC_PIE)
  cli_test(sim.lean_load_path sim 0 "^needed: interpreter: 0 type: DYN$"
           sh -c "echo needed: $(readelf -d ${SIM} | sed -n 's/.*(NEEDED).*\\[\\(.*\\)\\]/\\1/p') interpreter: $(readelf -lW ${SIM} | grep -c 'program interpreter') type: $(readelf -h ${SIM} | sed -n 's/^ *Type: *\\([A-Z]*\\).*/\\1/p')")
else()
  cli_test(sim.lean_load_path sim 0 "^libm\\.so\\.6 libc\\.so\\.6 ld-linux-x86-64\\.so\\.2 $"
           sh -c "readelf -d ${SIM} | sed -n 's/.*(NEEDED).*\\[\\(.*\\)\\]/\\1/p' | tr '\\n' ' '")
endif()
cli_test(sim.urdf_arm_through_reexec sim 0 "e_pm rms .*\\[[^],]+(, [^],]+){6}\\]"
         ${SIM} --config ${PROJECT_SOURCE_DIR}/config/panda_sine.yaml --duration 0.2 --set run.window_s=0.2 --quiet
         --out ${OUT}/urdf_reexec)
cli_test(sim.urdf_reexec_bad_file sim 1 "teleop_sim: config error: .*arm.urdf_path: URDF ${DATA}/no_limit.urdf: urdfdom cannot parse the file"
         ${SIM} --config ${PROJECT_SOURCE_DIR}/config/panda_sine.yaml --set arm.urdf_path=${DATA}/no_limit.urdf
         --out ${OUT}/s)
# Without teleop_sim_urdf beside it, a URDF arm is refused with its path (a copy of teleop_sim alone).
cli_test(sim.urdf_without_urdf_build sim 1 "teleop_sim: config error: .*cannot start ${OUT}/lone/teleop_sim_urdf \\(No such file"
         sh -c "mkdir -p ${OUT}/lone && cp ${SIM} ${OUT}/lone/teleop_sim && ${OUT}/lone/teleop_sim --config ${PROJECT_SOURCE_DIR}/config/panda_sine.yaml --out ${OUT}/s")

# ---- the DDS programs (the command line and the config are checked before any DDS entity)
if(TARGET master_node AND TARGET slave_node AND TARGET channel_shaper AND TARGET fake_arm_driver)
  foreach(node master_node slave_node)
    set(NODE $<TARGET_FILE:${node}>)
    set(ARGS --config ${CFG} --out ${OUT}/${node} --start-at-ns 1)
    cli_test(${node}.help sim 0 "--start-at-ns" ${NODE} --help)
    cli_test(${node}.missing_start sim 1 "^${node}: usage error: --start-at-ns is required" ${NODE} --config ${CFG} --out ${OUT}/n)
    cli_test(${node}.start_negative sim 1 "--start-at-ns: must be a decimal integer in \\[1, 9223372036854775807\\]"
             ${NODE} --config ${CFG} --out ${OUT}/n --start-at-ns -5)
    cli_test(${node}.duration_inf sim 1 "${node}: usage error: --duration: must be a finite number in \\(0, 1e\\+06\\]"
             ${NODE} ${ARGS} --duration inf)
    cli_test(${node}.match_timeout_nan sim 1 "--match-timeout: must be a finite number in \\(0, 3600\\]"
             ${NODE} ${ARGS} --match-timeout nan)
    cli_test(${node}.rt_priority sim 1 "--rt-priority: must be a decimal integer in \\[0, 99\\] \\(got '100'\\)"
             ${NODE} ${ARGS} --rt-priority 100)
    cli_test(${node}.arm_choice sim 1 "${node}: usage error: --arm" ${NODE} ${ARGS} --arm robot)
    cli_test(${node}.rate_above_loop sim 1
             "${node}: config error: .*run.rate_hz: must be <= 10000 Hz for a node's control loop \\(got 20000\\) \\(from --set run.rate_hz=20000\\)"
             ${NODE} ${ARGS} --set run.rate_hz=20000)
    cli_test(${node}.two_documents sim 1 "${node}: config error: .*two_documents.yaml:3: holds more than one YAML document"
             ${NODE} --config ${DATA}/two_documents.yaml --out ${OUT}/n --start-at-ns 1)
    # --check-config (the launchers' check of every pair): no --out or --start-at-ns needed, starts nothing.
    cli_test(${node}.check_config_ok sim 0 "^${node}: config ok: " ${NODE} --config ${CFG} --check-config --duration 30)
    cli_test(${node}.check_config_bad sim 1 "${node}: config error: .*run.rate_hz: must be <= 10000 Hz"
             ${NODE} --config ${CFG} --check-config --set run.rate_hz=20000)
    cli_test(${node}.duration_and_set sim 1 "^${node}: usage error: --duration and --set run.duration_s=5 both set run.duration_s"
             ${NODE} --config ${CFG} --check-config --set run.duration_s=5 --duration 30)
    cli_test(${node}.duration_not_whole_periods sim 1 "${node}: config error: .*run.duration_s: must be a whole number of periods"
             ${NODE} --config ${CFG} --check-config --duration 30.0005)
    # --duration meets the checks of settings that a run that long never reaches (overrides_with_duration).
    cli_test(${node}.duration_below_min_delay sim 1
             "${node}: config error: .*channel.forward.value_s: every delay is at least 5 s, not shorter than the run \\(run.duration_s = 2 s\\)"
             ${NODE} --config ${CFG} --check-config --set channel.forward.process=constant --set channel.forward.value_s=5
             --set run.window_s=1 --duration 2)
    cli_test(${node}.telemetry_not_dividing sim 1 "${node}: config error: .*run.telemetry_rate_hz: must divide run.rate_hz"
             ${NODE} --config ${CFG} --check-config --set run.telemetry_rate_hz=300)
    # Refused at once, not waited for: a start more than 24 h ahead (runtime::check_start_ahead).
    cli_test(${node}.start_far_ahead sim 1 "--start-at-ns lies [0-9]+ s in the future, more than 24 h"
             ${NODE} --config ${CFG} --out ${OUT}/${node}_far --start-at-ns 9223372036854775807 --set dds.domain=161)
    # A topic prefix --check-config accepts is one Cyclone accepts (teleop/util/topic_name_rule.hpp).
    cli_test(${node}.check_config_topic_prefix sim 1
             "${node}: config error: .*dds.topic_prefix: must give topic names Cyclone DDS accepts.*not starting with a digit"
             ${NODE} --config ${CFG} --check-config --set dds.topic_prefix=9abc)
    cli_test(${node}.pairs_list_refused sim 1
             "${node}: config error: .*three_pairs.yaml:[0-9]+: pairs: the launcher .* expands a pairs list"
             ${NODE} --config ${PROJECT_SOURCE_DIR}/config/pairs/three_pairs.yaml --check-config)
  endforeach()

  set(SHAPER $<TARGET_FILE:channel_shaper>)
  cli_test(shaper.help sim 0 "--grace" ${SHAPER} --help)
  cli_test(shaper.missing_config sim 1 "^channel_shaper: usage error: --config is required" ${SHAPER} --out ${OUT}/sh)
  cli_test(shaper.grace_nan sim 1 "--grace: must be a finite number in \\[0, 3600\\]" ${SHAPER} --config ${CFG} --out ${OUT}/sh --grace nan)
  cli_test(shaper.duration_zero sim 1 "--duration: must be a finite number in \\(0, 1e\\+06\\] \\(got '0'\\)"
           ${SHAPER} --config ${CFG} --out ${OUT}/sh --duration 0)
  cli_test(shaper.bad_config sim 1 "channel_shaper: config error: .*channel.backward.loss: must be in \\[0, 1\\)"
           ${SHAPER} --config ${CFG} --out ${OUT}/sh --set channel.backward.loss=1)
  cli_test(shaper.duration_and_set sim 1 "^channel_shaper: usage error: --duration and --set run.duration_s=5 both set run.duration_s"
           ${SHAPER} --config ${CFG} --out ${OUT}/sh --set run.duration_s=5 --duration 1)
  # --duration is checked as run.duration_s is (overrides_with_duration): a whole number of periods,
  # the final window inside it, no setting a run that long never reaches. The start far ahead keeps
  # a shaper that let them through from starting DDS: it refuses the start instead.
  set(SHAPER_FAR ${SHAPER} --config ${CFG} --out ${OUT}/sh_far --set dds.domain=161 --start-at-ns 9223372036854775807)
  cli_test(shaper.duration_below_min_delay sim 1
           "^channel_shaper: config error: .*channel.forward.value_s: every delay is at least 5 s, not shorter than the run \\(run.duration_s = 2 s\\): no sample sent on channel.forward would ever arrive"
           ${SHAPER_FAR} --set channel.forward.process=constant --set channel.forward.value_s=5 --set run.window_s=1 --duration 2)
  cli_test(shaper.duration_before_outage sim 1
           "^channel_shaper: config error: .*channel.backward.outage: window \\[0\\] = \\[3, 4\\) starts at or after the end of the run \\(run.duration_s = 2 s\\): it would have no effect"
           ${SHAPER_FAR} "--set=channel.backward.outage=[[3, 4]]" --set run.window_s=1 --duration 2)
  cli_test(shaper.duration_shorter_than_window sim 1
           "^channel_shaper: config error: .*run.window_s: must be <= run.duration_s \\(got 20 > 2\\)"
           ${SHAPER_FAR} --duration 2)
  cli_test(shaper.duration_not_whole_periods sim 1
           "^channel_shaper: config error: .*run.duration_s: must be a whole number of periods: run.duration_s \\* run.rate_hz = 1.2345 \\* 1000 = 1234.5 ticks \\(from --set run.duration_s=1.2345\\)"
           ${SHAPER_FAR} --set run.window_s=1 --duration 1.2345)
  cli_test(shaper.rate_above_loop sim 1 "run.rate_hz: must be <= 10000 Hz for the shaper's release loop"
           ${SHAPER} --config ${CFG} --out ${OUT}/sh --set run.rate_hz=50000)
  # A DDS failure is 4: a Cyclone XML that does not parse (domain 231 of this suite).
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/broken_cyclonedds.xml "<CycloneDDS><Domain><NoSuchElement/></Domain></CycloneDDS>\n")
  cli_test(shaper.dds_error sim 4 "channel_shaper: DDS error"
           ${SHAPER} --config ${CFG} --out ${OUT}/sh --set dds.domain=231 --duration 1 --set run.window_s=1 --grace 0
           --dds-config ${CMAKE_CURRENT_BINARY_DIR}/broken_cyclonedds.xml)

  # A domain above 232 with the default port mapping: Cyclone's "port numbers ... out of range" on
  # stderr, and the error says what to do (teleop::dds::Participant; no socket is opened).
  cli_test(shaper.high_domain_hint sim 4
           "channel_shaper: DDS error: dds_create_participant\\(domain 240\\).* failed: .*; domain 240 is above 232.*high_domains.xml appended to CYCLONEDDS_URI"
           ${SHAPER} --config ${CFG} --out ${OUT}/sh_high --set dds.domain=240 --duration 1 --set run.window_s=1 --grace 0
           --dds-config ${PROJECT_SOURCE_DIR}/config/cyclonedds/loopback.xml)

  # Buffers that cannot be allocated are refused at start, with the sizes and the rule: 10 kHz with
  # 200 s delays needs ~470 MB; the address space is limited to 600 MB (a participant on domain 231).
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/shaper_10khz_200s.yaml
       "run: {rate_hz: 10000, window_s: 1}\nchannel:\n  forward: {process: uniform, min_s: 0, max_s: 200}\n  backward: {process: uniform, min_s: 0, max_s: 200}\ndds: {domain: 231, topic_prefix: cli_memory}\n")
  cli_test(shaper.memory_refused_at_start sim 2
           "channel_shaper: error: channel_shaper fwd: cannot allocate the delay line: 2010256 samples x [0-9]+ bytes = [0-9]+ MB \\(run.rate_hz 10000 x \\(max delay 200 s \\+ 1 s\\) \\+ 256\\)"
           sh -c "ulimit -v 600000 && exec ${SHAPER} --config ${CMAKE_CURRENT_BINARY_DIR}/shaper_10khz_200s.yaml --out ${OUT}/shmem --duration 1 --grace 0")

  cli_test(shaper.start_far_ahead sim 1 "^channel_shaper: --start-at-ns lies [0-9]+ s in the future, more than 24 h"
           ${SHAPER} --config ${CFG} --out ${OUT}/sh_far --set dds.domain=161 --duration 1 --set run.window_s=1
           --start-at-ns 9223372036854775807)

  set(DRIVER $<TARGET_FILE:fake_arm_driver>)
  set(DARGS --config ${CFG} --side slave --start-at-ns 1)
  cli_test(driver.help sim 0 "--command-deadline" ${DRIVER} --help)
  cli_test(driver.side_choice sim 1 "^fake_arm_driver: usage error: --side" ${DRIVER} --config ${CFG} --side left --start-at-ns 1)
  cli_test(driver.deadline_range sim 1 "--command-deadline: must be a finite number in \\[0.05, 0.95\\] \\(got '1'\\)"
           ${DRIVER} ${DARGS} --command-deadline 1)
  cli_test(driver.duration_nan sim 1 "--duration: must be a finite number" ${DRIVER} ${DARGS} --duration nan)
  cli_test(driver.duration_and_set sim 1 "^fake_arm_driver: usage error: --duration and --set run.duration_s=5 both set run.duration_s"
           ${DRIVER} ${DARGS} --set run.duration_s=5 --duration 1)
  cli_test(driver.start_far_ahead sim 1 "^fake_arm_driver: .*--start-at-ns lies 7[0-9]{9} s in the future, more than 24 h"
           ${DRIVER} --config ${CFG} --side master --set dds.domain=161 --duration 1 --set run.window_s=1
           --start-at-ns 9223372036854775807)
  cli_test(driver.bad_config sim 1 "fake_arm_driver: config error: .*run.telemetry_rate_hz: must be <= run.rate_hz"
           ${DRIVER} ${DARGS} --set run.telemetry_rate_hz=5000)
endif()

set(DARGS_TOOL $<TARGET_FILE:driver_args>)
# ---- examples/minimal_arm_driver (the plain-C driver): its options refused with the option named,
# before any DDS participant.
if(TARGET minimal_arm_driver)
  set(MAD $<TARGET_FILE:minimal_arm_driver>)
  cli_test(minimal_driver.side sim 1 "^minimal_arm_driver: --side: expected master or slave, got 'left'"
           ${MAD} --side left --start-at-ns 1 --tau-max 100)
  cli_test(minimal_driver.tau_max_required sim 1 "^minimal_arm_driver: --tau-max: required" ${MAD} --side master --start-at-ns 1)
  cli_test(minimal_driver.tau_max_count sim 1 "--tau-max: expected 2 comma-separated numbers \\(or one\\), got more in '1,2,3'"
           ${MAD} --side master --start-at-ns 1 --tau-max 1,2,3 --n 2)
  cli_test(minimal_driver.tau_max_nan sim 1 "--tau-max: expected a number, got 'nan'" ${MAD} --side master --start-at-ns 1 --tau-max 1,nan)
  cli_test(minimal_driver.tau_max_negative sim 1 "--tau-max: joint 2: expected > 0, got -1"
           ${MAD} --side master --start-at-ns 1 --tau-max 1,-1)
  cli_test(minimal_driver.joints sim 1 "--n: expected an integer in \\[1, 16\\], got '17'" ${MAD} --side master --start-at-ns 1 --tau-max 1 --n 17)
  cli_test(minimal_driver.action sim 1 "--safe-action: expected hold_damped or zero_torque, got 'brake'"
           ${MAD} --side master --start-at-ns 1 --tau-max 1 --safe-action brake)
  cli_test(minimal_driver.start_text sim 1 "--start-at-ns: expected an integer \\(ns\\), got '5s'" ${MAD} --side master --start-at-ns 5s --tau-max 1)
  cli_test(minimal_driver.start_past sim 1 "--start-at-ns: the start lies more than 2 s in the past" ${MAD} --side master --start-at-ns 1 --tau-max 1)
  cli_test(minimal_driver.start_far_ahead sim 1 "--start-at-ns: the start lies more than 24 h ahead"
           ${MAD} --side master --start-at-ns 9223372036854775807 --tau-max 1)
  cli_test(minimal_driver.unknown sim 1 "unknown option '--bogus'" ${MAD} --bogus 1)
  # What driver_args prints, the driver takes: the 7-joint Panda's slave options parse, and the
  # driver stops only at the start check (a start 2 s in the past).
  cli_test(minimal_driver.takes_driver_args tools 1 "^minimal_arm_driver: --start-at-ns: the start lies more than 2 s in the past"
           sh -c "${MAD} $(${DARGS_TOOL} ${PROJECT_SOURCE_DIR}/config/panda_sine.yaml --side slave) --start-at-ns 1")
endif()

# ---- driver_args (examples/minimal_arm_driver's options from a config; DARGS_TOOL is set above)
cli_test(driver_args.master tools 0
         "^--side master --domain 0 --prefix teleop --rate 1000 --n 2 --tau-max 100,50 --deadline-periods 20 --safe-action hold_damped --damping 5,1$"
         ${DARGS_TOOL} ${CFG} --side master)
cli_test(driver_args.overrides tools 0 "--rate 2000 --n 2 .*--deadline-periods 40 --safe-action zero_torque"
         ${DARGS_TOOL} ${CFG} --side slave --set run.rate_hz=2000 --set safety.driver_deadline_periods=40
         --set safety.driver_safe_action=zero_torque)
cli_test(driver_args.side tools 1 "^driver_args: usage error: --side: left not in \\{master,slave\\}" ${DARGS_TOOL} ${CFG} --side left)
cli_test(driver_args.bad_config tools 1 "^driver_args: .*run.rate_hz: must be in \\[1, 100000\\]"
         ${DARGS_TOOL} ${CFG} --side master --set run.rate_hz=0.5)
# The secure profile: the nodes' participants would not match the example's plain one.
cli_test(driver_args.secure tools 1 "^driver_args: security.enabled: .*minimal_arm_driver has no DDS Security"
         sh -c "${PROJECT_SOURCE_DIR}/launch_scripts/make_security.sh --out ${OUT}/driver_args_sec >/dev/null && ${DARGS_TOOL} ${CFG} --side master --set security.enabled=true --set security.dir=${OUT}/driver_args_sec")

# ---- arm_gains (its design options and --q0 as the config's numbers: finite, in range; --q0 inside the URDF limits)
set(GAINS $<TARGET_FILE:arm_gains>)
set(PANDA ${PROJECT_SOURCE_DIR}/config/panda_sine.yaml)
cli_test(arm_gains.ok tools 0 "^gamma:" ${GAINS} ${PANDA} --q0 0,0,0,-0.3,0,0.05,0)
cli_test(arm_gains.q0_nan tools 1
         "^arm_gains: usage error: --q0: entry 1 must be a finite number in \\[-1e\\+12, 1e\\+12\\] \\(got 'nan'\\)"
         ${GAINS} ${PANDA} --q0 nan,0,0,-0.3,0,0.05,0)
cli_test(arm_gains.q0_outside_limits tools 1
         "^arm_gains: usage error: --q0: entry 4 must lie within the URDF limits \\[-3.0718, -0.0698\\] rad of joint 'panda_joint4' \\(got 5\\)"
         ${GAINS} ${PANDA} --q0 0,0,0,5,0,0.05,0)
cli_test(arm_gains.q0_length tools 1 "^arm_gains: usage error: --q0 has 2 entries, the arm has 7 joints" ${GAINS} ${PANDA} --q0 0,0)
cli_test(arm_gains.pole_inf tools 1 "^arm_gains: usage error: --pole: must be a finite number in \\(0, 1e\\+12\\] \\(got 'inf'\\)"
         ${GAINS} ${PANDA} --pole inf)
cli_test(arm_gains.rms_floor tools 1 "--rms-floor: must be a finite number in \\(0, 1\\] \\(got '2'\\)" ${GAINS} ${PANDA} --rms-floor 2)

# ---- merge_summaries
if(TARGET merge_summaries)
  set(MERGE $<TARGET_FILE:merge_summaries>)
  set(J ${CMAKE_CURRENT_BINARY_DIR}/empty.json)
  file(WRITE ${J} "{}\n")
  cli_test(merge.missing_option tools 1 "^merge_summaries: usage error: --master is required" ${MERGE} --slave ${J} --shaper ${J} --out ${OUT}/m.json)
  cli_test(merge.exit_code_text tools 1 "merge_summaries: usage error: --exit-code: expected name=code with code in \\[0, 255\\] \\(got 'shaper=abc'\\)"
           ${MERGE} --master ${J} --slave ${J} --shaper ${J} --out ${OUT}/m.json --exit-code shaper=abc)
  cli_test(merge.wall_nan tools 1 "--launch-wall-s: must be a finite number" ${MERGE} --master ${J} --slave ${J} --shaper ${J}
           --out ${OUT}/m.json --launch-wall-s nan)
  cli_test(merge.unreadable_input tools 2 "merge_summaries: cannot open .*absent.json" ${MERGE} --master ${OUT}/absent.json
           --slave ${J} --shaper ${J} --out ${OUT}/m.json)
endif()

# ---- the bench programs' own options (bench/ is added after tests/: test the option, not the target)
if(TELEOP_BUILD_BENCH AND TARGET channel_shaper)
  cli_test(bench.feed_rate_nan tools 1 "^dds_feed: usage error: --rate: must be a finite number in \\(0, 100000\\]"
           $<TARGET_FILE:dds_feed> --rate nan)
  cli_test(bench.feed_domain tools 1 "--domain: must be a decimal integer in \\[0, 232\\]" $<TARGET_FILE:dds_feed> --domain 300)
  cli_test(bench.latency_samples tools 1 "^dds_latency_bench: usage error: --samples: must be a decimal integer"
           $<TARGET_FILE:dds_latency_bench> --samples -1)
  cli_test(bench.feed_keep_last tools 1 "--keep-last: must be a decimal integer in \\[0, 100000\\]"
           $<TARGET_FILE:dds_feed> --keep-last -1)
  cli_test(bench.feed_max_blocking tools 1 "--max-blocking-ms: must be a finite number in \\[0, 1000\\] \\(got '-1'\\)"
           $<TARGET_FILE:dds_feed> --max-blocking-ms -1)
  cli_test(bench.latency_keep_last tools 1 "--keep-last: must be a decimal integer in \\[0, 256\\]"
           $<TARGET_FILE:dds_latency_bench> --keep-last 1e3)
endif()
if(TELEOP_BUILD_BENCH AND TARGET teleop_runtime)
  cli_test(bench.bare_loop_rate tools 1 "^bare_loop: usage error: --rate: must be a finite number in \\[1, 100000\\] \\(got '0'\\)"
           $<TARGET_FILE:bare_loop> --rate 0)
  cli_test(bench.bare_loop_duration tools 1 "--duration: must be a finite number in \\(0, 86400\\] \\(got 'nan'\\)"
           $<TARGET_FILE:bare_loop> --duration nan)
  cli_test(bench.bare_loop_rt_priority tools 1 "--rt-priority: must be a decimal integer in \\[0, 99\\]"
           $<TARGET_FILE:bare_loop> --rt-priority 100)
endif()
# ---- bench/rates.sh (refused before anything starts)
cli_test(bench.rates_over_node_limit tools 1 "^rates.sh: usage error: --rates: 20000 Hz is outside 1..10000"
         ${PROJECT_SOURCE_DIR}/bench/rates.sh --rates 1000,20000 --build-dir ${CMAKE_BINARY_DIR})
cli_test(bench.rates_duration tools 1 "^rates.sh: usage error: --duration must be a positive number of seconds, got '0'"
         ${PROJECT_SOURCE_DIR}/bench/rates.sh --duration 0 --build-dir ${CMAKE_BINARY_DIR})
cli_test(bench.rates_list tools 1 "^rates.sh: usage error: --rates must be comma-separated whole Hz, got '1k'"
         ${PROJECT_SOURCE_DIR}/bench/rates.sh --rates 1k --build-dir ${CMAKE_BINARY_DIR})
# ---- the shared-memory launch helpers (no RouDi is started by these)
cli_test(launch.roudi_action tools 1 "^roudi.sh: first argument must be start, stop or status"
         ${PROJECT_SOURCE_DIR}/launch_scripts/roudi.sh restart)
cli_test(launch.roudi_start_no_dir tools 1 "^roudi.sh: start needs --dir DIR" ${PROJECT_SOURCE_DIR}/launch_scripts/roudi.sh start)
cli_test(launch.run_shm_secure tools 1 "^run.sh: --shm and --secure cannot be combined"
         ${PROJECT_SOURCE_DIR}/launch_scripts/run.sh --shm --secure --no-build)
cli_test(launch.run_cpus_missing_cpu tools 1 "^run.sh: --cpus: CPU 4096 does not exist"
         ${PROJECT_SOURCE_DIR}/launch_scripts/run.sh --cpus 0/4096/- --no-build)
cli_test(launch.run_duration_zero tools 1 "^run.sh: --duration must be a positive number of seconds, got '0.0'"
         ${PROJECT_SOURCE_DIR}/launch_scripts/run.sh --no-build --duration 0.0)
cli_test(launch.run_cpus_form tools 1 "^run.sh: --cpus must be MASTER/SLAVE/SHAPER"
         ${PROJECT_SOURCE_DIR}/launch_scripts/run.sh --cpus 0,1 --no-build)

# ---- run_hosts.sh and the start scripts (nothing starts: refused before any host is reached)
set(LS ${PROJECT_SOURCE_DIR}/launch_scripts)
set(HOSTS_BAD ${CMAKE_CURRENT_BINARY_DIR}/hosts_bad.yaml)
file(WRITE ${HOSTS_BAD} "hosts:\n  a: {address: 10.0.0.1, adress: 10.0.0.9}\nroles: {master: a, slave: a, shaper: a}\n")
set(HOSTS_NS ${PROJECT_SOURCE_DIR}/config/hosts/netns.yaml)
cli_test(run_hosts.no_hosts_file tools 1 "^run_hosts.sh: HOSTS.yaml is required" ${LS}/run_hosts.sh --build-dir ${CMAKE_BINARY_DIR})
cli_test(run_hosts.unknown_key tools 1 "run_hosts.sh: error: .*hosts_bad.yaml: hosts.a: unknown key 'adress'"
         ${LS}/run_hosts.sh ${HOSTS_BAD} --build-dir ${CMAKE_BINARY_DIR})
cli_test(run_hosts.high_domain tools 1 "dds.domain: run_hosts.sh needs a domain in 0..232.*got 240"
         ${LS}/run_hosts.sh ${HOSTS_NS} --set dds.domain=240 --build-dir ${CMAKE_BINARY_DIR})
# The config lies outside the repository (the build tree may lie inside it): a fresh temporary file.
cli_test(run_hosts.config_outside_repo tools 1 "config '[^']*/teleop_cli_outside_[^']*[.]yaml' is not inside the repository"
         ${CMAKE_CURRENT_SOURCE_DIR}/with_outside_config.sh ${LS}/run_hosts.sh ${HOSTS_NS} @OUTSIDE_CONFIG@
         --build-dir ${CMAKE_BINARY_DIR})
cli_test(run_hosts.lead tools 1 "^run_hosts.sh: --lead must be at least 2 s, got '1'" ${LS}/run_hosts.sh ${HOSTS_NS} --lead 1)
cli_test(start_shaper.node_option tools 1 "^start_shaper.sh: --match-timeout is a node option: the shaper process has no --match-timeout"
         ${LS}/start_shaper.sh --match-timeout 10)
cli_test(start_shaper.process_rt_priority tools 1 "^start_shaper.sh: --process-rt-priority must be 0..98, got '99'"
         ${LS}/start_shaper.sh --process-rt-priority 99)

# A leading zero is refused by the scripts' own message (bash would read 08 as octal and print its error).
cli_test(launch.run_rt_priority_leading_zero tools 1 "^run.sh: --rt-priority must be 0..98, got '08'"
         ${PROJECT_SOURCE_DIR}/launch_scripts/run.sh --no-build --rt-priority 08)
cli_test(launch.run_shaper_spin_leading_zero tools 1 "^run.sh: --shaper-spin-us must be 0..1000 .*got '09'"
         ${PROJECT_SOURCE_DIR}/launch_scripts/run.sh --no-build --shaper-spin-us 09)
cli_test(run_hosts.shaper_rt_priority tools 1 "^run_hosts.sh: --shaper-rt-priority must be 0..98, got 'x'"
         ${LS}/run_hosts.sh ${HOSTS_NS} --shaper-rt-priority x)
cli_test(launch.run_shaper_spin tools 1 "^run.sh: --shaper-spin-us must be 0..1000 \\(us; channel_shaper --release-spin-us\\), got '-5'"
         ${PROJECT_SOURCE_DIR}/launch_scripts/run.sh --no-build --shaper-spin-us -5)
cli_test(shaper.release_spin tools 1 "^channel_shaper: usage error: --release-spin-us: must be a decimal integer in \\[0, 1000\\] \\(got '1001'\\)"
         $<TARGET_FILE:channel_shaper> --config ${PROJECT_SOURCE_DIR}/config/case1_sine.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/rs --release-spin-us 1001)
cli_test(shaper.future_tolerance tools 1 "^channel_shaper: usage error: --future-tolerance-ms: must be a finite number in \\[0, 10000\\] \\(got 'inf'\\)"
         $<TARGET_FILE:channel_shaper> --config ${PROJECT_SOURCE_DIR}/config/case1_sine.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/ft --future-tolerance-ms inf)
cli_test(start_arm.future_tolerance tools 1 "^start_process.sh arm_master: --future-tolerance-ms is an option of the nodes and the shaper"
         ${LS}/start_process.sh arm_master --future-tolerance-ms 20)
cli_test(shaper.raw_keep_last tools 1 "^channel_shaper: usage error: --raw-keep-last: must be a decimal integer in \\[0, 256\\] \\(got '300'\\)"
         $<TARGET_FILE:channel_shaper> --config ${PROJECT_SOURCE_DIR}/config/case1_sine.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/rk --raw-keep-last 300)
cli_test(run_hosts.shm tools 1 "^run_hosts.sh: --shm is for one host \\(run.sh --shm\\): Cyclone's shared memory joins only processes on the same host"
         ${LS}/run_hosts.sh ${HOSTS_NS} --shm)
cli_test(run_hosts.arm tools 1 "^run_hosts.sh: --arm must be simulated or external, got 'real'" ${LS}/run_hosts.sh ${HOSTS_NS} --arm real)
cli_test(start_arm.node_option tools 1 "^start_process.sh arm_master: --match-timeout is a node option: the arm_master process has no --match-timeout"
         ${LS}/start_process.sh arm_master --match-timeout 5)
cli_test(start_master.grace tools 1 "^start_master.sh: --grace is a channel_shaper option" ${LS}/start_master.sh --grace 2)
cli_test(start_slave.help tools 0 "--future-tolerance-ms MS" ${LS}/start_slave.sh --help)

# ---- the launchers' run folder, repeated options and option names as values (refused before anything starts)
set(USED_OUT ${CMAKE_CURRENT_BINARY_DIR}/used_run)  # a previous run's folder: its files must never be read as a new run's
file(WRITE ${USED_OUT}/master/config.yaml "run: {duration_s: 2}\n")
file(WRITE ${USED_OUT}/slave/summary.json "{}\n")
cli_test(launch.run_out_not_empty tools 1 "^run.sh: --out '${USED_OUT}' exists and is not empty .*choose another folder or remove it"
         ${LS}/run.sh --no-build --build-dir ${CMAKE_BINARY_DIR} --duration 2 --out ${USED_OUT})
cli_test(run_hosts.out_not_empty tools 1 "^run_hosts.sh: --out '${USED_OUT}' exists and is not empty .*choose another folder or remove it"
         ${LS}/run_hosts.sh ${HOSTS_NS} --build-dir ${CMAKE_BINARY_DIR} --out ${USED_OUT})
# start_process.sh: the process's own DIR/<kind>/ (DIR itself is shared by the processes of a host).
cli_test(start_slave.out_not_empty tools 1 "^start_slave.sh: the slave folder of --out '${USED_OUT}/slave' exists and is not empty"
         ${LS}/start_slave.sh --start-at-ns 1 --iface lo --peer 127.0.0.1 --build-dir ${CMAKE_BINARY_DIR} --out ${USED_OUT})
# The watchdog stopping a run that outlives its plan fails the run (stand-in programs that never end: ~35 s).
cli_test(launch.run_watchdog_fails tools 1
         "^run.sh: FAILED: the watchdog stopped processes still running 30 s after the planned end of 1 s"
         sh -c "rm -rf ${OUT}/watchdog ${OUT}/watchdog_bin && ${CMAKE_CURRENT_SOURCE_DIR}/fake_build.sh ${OUT}/watchdog_bin && ${LS}/run.sh --no-build --no-plot --build-dir ${OUT}/watchdog_bin --duration 1 --out ${OUT}/watchdog")
set_tests_properties(cli.launch.run_watchdog_fails PROPERTIES TIMEOUT 120 COST 35)  # started early: 35 s mostly asleep
cli_test(launch.run_duration_twice tools 1 "^run.sh: --duration given twice \\(give it once\\)"
         ${LS}/run.sh --no-build --duration 30 --duration 2 --out ${OUT}/r3)
cli_test(launch.run_out_option_as_value tools 1 "^run.sh: option --out needs a value, got the option '--no-plot'"
         ${LS}/run.sh --no-build --duration 2 --out --no-plot)
cli_test(run_hosts.duration_twice tools 1 "^run_hosts.sh: --duration given twice" ${LS}/run_hosts.sh ${HOSTS_NS} --duration 5 --duration 6)
cli_test(run_hosts.lead_option_as_value tools 1 "^run_hosts.sh: option --lead needs a value, got the option '--no-plot'"
         ${LS}/run_hosts.sh ${HOSTS_NS} --lead --no-plot)
cli_test(start_shaper.iface_twice tools 1 "^start_shaper.sh: --iface given twice" ${LS}/start_shaper.sh --iface lo --iface eth0)
cli_test(start_master.out_option_as_value tools 1 "^start_master.sh: option --out needs a value, got the option '--join'"
         ${LS}/start_master.sh --out --join)
cli_test(launch.cyclonedds_xml_iface_twice tools 1 "^make_cyclonedds_xml.sh: --iface given twice"
         ${LS}/make_cyclonedds_xml.sh --iface lo --iface eth0 --peer 127.0.0.1)
cli_test(launch.cyclonedds_xml_option_as_value tools 1 "^make_cyclonedds_xml.sh: option --out needs a value, got the option '--no-self'"
         ${LS}/make_cyclonedds_xml.sh --iface lo --peer 127.0.0.1 --out --no-self)
cli_test(launch.cyclonedds_xml_unknown tools 1 "^make_cyclonedds_xml.sh: unknown argument '--bogus'" ${LS}/make_cyclonedds_xml.sh --bogus)
cli_test(launch.cyclonedds_xml_bad_peer tools 1 "^make_cyclonedds_xml.sh: --peer '999.1.1.1' is not a valid IPv4 address"
         ${LS}/make_cyclonedds_xml.sh --iface lo --no-self --peer 999.1.1.1)
cli_test(launch.cyclonedds_xml_bad_port tools 1 "^make_cyclonedds_xml.sh: --peer '10.0.0.2:70000': the port must be 1..65535"
         ${LS}/make_cyclonedds_xml.sh --iface lo --no-self --peer 10.0.0.2:70000)
cli_test(launch.cyclonedds_xml_peers tools 0 "Peer Address=\"10.0.0.2\"/>.*Peer Address=\"lab-b.example:7410\"/>"
         sh -c "${LS}/make_cyclonedds_xml.sh --iface lo --no-self --peer 10.0.0.2 --peer lab-b.example:7410 | tr -d '\\n'")

# ---- merge_summaries: summaries of one run only, each process's exit code once
if(TARGET merge_summaries)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/start_a.json "{\"start\": {\"start_at_ns\": 1000}, \"start_ns\": 1000}\n")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/start_b.json "{\"start\": {\"start_at_ns\": 2000}, \"start_ns\": 2000}\n")
  set(SA ${CMAKE_CURRENT_BINARY_DIR}/start_a.json)
  set(SB ${CMAKE_CURRENT_BINARY_DIR}/start_b.json)
  cli_test(merge.different_runs tools 1
           "^merge_summaries: usage error: the summaries are of different runs \\(master start.start_at_ns 1000, slave start.start_at_ns 2000, shaper start_ns 1000\\)"
           ${MERGE} --master ${SA} --slave ${SB} --shaper ${SA} --out ${OUT}/m.json)
  cli_test(merge.other_run_than_start tools 1 "^merge_summaries: usage error: the summaries are of another run .* than --start-at-ns 3000"
           ${MERGE} --master ${SA} --slave ${SA} --shaper ${SA} --out ${OUT}/m.json --start-at-ns 3000)
  cli_test(merge.start_missing tools 1 "^merge_summaries: usage error: --start-at-ns 1000: the master, slave, shaper summary carries no common start"
           ${MERGE} --master ${J} --slave ${J} --shaper ${J} --out ${OUT}/m.json --start-at-ns 1000)
  cli_test(merge.exit_code_twice tools 1 "^merge_summaries: usage error: --exit-code: master given twice \\(master=0 and 'master=1'\\)"
           ${MERGE} --master ${J} --slave ${J} --shaper ${J} --out ${OUT}/m.json --exit-code master=0 --exit-code master=1)
  cli_test(merge.exit_code_unknown tools 1 "^merge_summaries: usage error: --exit-code: unknown process 'foo'"
           ${MERGE} --master ${J} --slave ${J} --shaper ${J} --out ${OUT}/m.json --exit-code foo=0)
endif()
cli_test(launch.make_security_option_as_value tools 1 "^make_security.sh: option --prefix needs a value, got the option '--unit'"
         ${LS}/make_security.sh --out ${OUT}/sec --prefix --unit a)
cli_test(launch.make_security_out_twice tools 1 "^make_security.sh: --out given twice" ${LS}/make_security.sh --out ${OUT}/sec --out ${OUT}/sec2)
cli_test(launch.roudi_dir_option_as_value tools 1 "^roudi.sh: option --dir needs a value, got the option '--config'"
         ${LS}/roudi.sh start --dir --config)
