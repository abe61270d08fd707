# DDS tests: the RAII layer (hermetic in-process domain) and the real channel_shaper binary.
# Each executable that talks DDS uses its own domain id (201, 202) so parallel ctest runs stay apart.
idlc_generate(TARGET teleop_test_types_idl
              FILES ${CMAKE_CURRENT_SOURCE_DIR}/test_types.idl
              WARNINGS no-implicit-extensibility)
add_library(teleop_test_types STATIC)
target_link_libraries(teleop_test_types PRIVATE teleop_test_types_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(teleop_test_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

add_executable(test_dds_layer test_dds_layer.cpp)
target_link_libraries(test_dds_layer PRIVATE teleop_dds teleop_msgs teleop_test_types GTest::gtest_main)
target_compile_definitions(test_dds_layer PRIVATE TEST_DDS_DOMAIN=201)
gtest_discover_tests(test_dds_layer DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds TIMEOUT 60)

if(TARGET channel_shaper)
  # Pure parts of the shaper: histogram, slot pool, CSV log, seeds, topic names.
  add_executable(test_dds_shaper_parts test_dds_shaper_parts.cpp)
  target_link_libraries(test_dds_shaper_parts PRIVATE channel_shaper_lib GTest::gtest_main)
  target_include_directories(test_dds_shaper_parts PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)  # scratch_dir.hpp
  gtest_discover_tests(test_dds_shaper_parts DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds TIMEOUT 60)

  # Starts the real channel_shaper binary on a private domain and measures its delayed stream.
  add_executable(test_dds_channel_shaper test_dds_channel_shaper.cpp)
  target_link_libraries(test_dds_channel_shaper PRIVATE teleop_dds teleop_msgs teleop_core teleop_runtime
                        nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(test_dds_channel_shaper PRIVATE TEST_DDS_DOMAIN=202
                             CHANNEL_SHAPER_EXE="$<TARGET_FILE:channel_shaper>"
                             TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(test_dds_channel_shaper channel_shaper)
  gtest_discover_tests(test_dds_channel_shaper DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds TIMEOUT 120)
endif()

if(TARGET teleop_node)
  # The nodes' parts without DDS traffic, in one executable, node_tests (label unit;
  # tests/CMakeLists.txt: teleop_gtest_bundle): test_node_wire_parts.cpp, the wire checks' stream
  # bounds from the config and the driver deadline; test_node_link_wire.cpp, the link samples' wire
  # codecs (issue 7), round trips per wire type and the received bounds; test_node_udp_buffers.cpp,
  # the processes' UDP receive buffer report (node_common/udp_buffers.hpp), own sockets only.
  teleop_gtest_bundle(node_tests unit FILES test_node_wire_parts.cpp test_node_link_wire.cpp test_node_udp_buffers.cpp
                      PROPERTIES TIMEOUT 60)
  target_link_libraries(node_tests PRIVATE teleop_node)
endif()

if(TARGET teleop_node)
  # DdsArmDriver against an in-process driver (domain 224): periods_since_update, deadline counts.
  add_executable(test_dds_arm_proxy_deadline test_dds_arm_proxy_deadline.cpp)
  target_link_libraries(test_dds_arm_proxy_deadline PRIVATE teleop_node GTest::gtest_main)
  gtest_discover_tests(test_dds_arm_proxy_deadline DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds TIMEOUT 60
                       ENVIRONMENT CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds/loopback.xml)
endif()

if(TARGET channel_shaper)
  # The end of a stream through the real shaper (issue 6 §2): in-band END marker, synthesised on
  # kill -9 of the sender, foreign writers ignored, a restarted writer locked. Domain 226.
  add_executable(stream_sender stream_sender.cpp)
  target_link_libraries(stream_sender PRIVATE teleop_dds teleop_msgs teleop_runtime)
  add_executable(test_dds_shaper_stream test_dds_shaper_stream.cpp)
  target_link_libraries(test_dds_shaper_stream PRIVATE teleop_dds teleop_msgs teleop_runtime nlohmann_json::nlohmann_json
                        GTest::gtest_main)
  target_compile_definitions(test_dds_shaper_stream PRIVATE TEST_DDS_DOMAIN=226
                             CHANNEL_SHAPER_EXE="$<TARGET_FILE:channel_shaper>"
                             STREAM_SENDER_EXE="$<TARGET_FILE:stream_sender>"
                             TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(test_dds_shaper_stream channel_shaper stream_sender)
  gtest_discover_tests(test_dds_shaper_stream DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds TIMEOUT 60 RUN_SERIAL TRUE)

  # The node's StreamWatch and the shaper's RawWriterLock: pure logic, no DDS traffic.
  if(TARGET teleop_node)
    add_executable(test_dds_stream_watch test_dds_stream_watch.cpp)
    target_link_libraries(test_dds_stream_watch PRIVATE teleop_node channel_shaper_lib GTest::gtest_main)
    gtest_discover_tests(test_dds_stream_watch DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds TIMEOUT 60)
  endif()
endif()

if(TARGET channel_shaper AND TARGET teleop_node)
  # The secure DDS profile (README "Secure profile"): dds_intruder publishes plausible MasterState
  # samples with or without credentials, dds_probe_reader counts what a slave-side reader gets per
  # writing participant; security_intruders.py runs them against the real channel_shaper.
  # Domain: DDS Security takes ids 0..230 only, so this helper's range (241-245) cannot be used;
  # id 220 (assigned to nobody) with config/cyclonedds/high_domains.xml, whose ports put it in the
  # unused gap after default-mapped domain 199: no other run on this host can share its ports.
  foreach(prog dds_intruder dds_probe_reader)
    add_executable(${prog} ${prog}.cpp)
    target_link_libraries(${prog} PRIVATE teleop_node)
  endforeach()
  get_filename_component(TELEOP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  add_test(NAME dds_security_intruders
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/security_intruders.py --repo ${TELEOP_ROOT}
                   --shaper $<TARGET_FILE:channel_shaper> --intruder $<TARGET_FILE:dds_intruder>
                   --reader $<TARGET_FILE:dds_probe_reader> --out ${CMAKE_CURRENT_BINARY_DIR}/security_run
                   --domain 220)
  set_tests_properties(dds_security_intruders PROPERTIES LABELS dds TIMEOUT 120
                       ENVIRONMENT "CYCLONEDDS_URI=file://${TELEOP_ROOT}/config/cyclonedds/loopback.xml,file://${TELEOP_ROOT}/config/cyclonedds/high_domains.xml")
  teleop_shared_experiment(dds_security_intruders DOMAINS 220)
  add_dependencies(dds_probe_reader channel_shaper dds_intruder)
endif()

if(TARGET channel_shaper AND TARGET teleop_node AND TELEOP_BUILD_BENCH)
  # The same-host shared-memory transport (issue 9): per-sample proof that iceoryx carries the data
  # (dds_latency_bench counts samples handed over by Cyclone's network threads), and run.sh --shm's
  # transport report. Skipped (77, reason printed) without iox-roudi or with another RouDi running.
  # Domains 216 (bench) and 217 (run.sh).
  get_filename_component(TELEOP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  add_test(NAME dds_shm_transport
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/shm_transport.py --repo ${TELEOP_ROOT}
                   --build-dir ${PROJECT_BINARY_DIR} --bench $<TARGET_FILE:dds_latency_bench>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/shm_transport)
  set_tests_properties(dds_shm_transport PROPERTIES LABELS dds RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77)
endif()

if(TARGET channel_shaper AND TARGET master_node AND TARGET slave_node AND TARGET merge_summaries)
  # The UDP receive buffers for 10 kHz (issue 9, "Higher rates"): the Cyclone configs ask for 4 MiB,
  # in a 3 s run.sh the processes report that the kernel gave their sockets that, and run.sh --cpus
  # pins the nodes' threads. Domain 232.
  get_filename_component(TELEOP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  add_test(NAME dds_udp_rcvbuf
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/udp_rcvbuf.py --repo ${TELEOP_ROOT}
                   --build-dir ${PROJECT_BINARY_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/udp_rcvbuf --domain 232)
  set_tests_properties(dds_udp_rcvbuf PROPERTIES LABELS dds RUN_SERIAL TRUE TIMEOUT 120)
endif()
