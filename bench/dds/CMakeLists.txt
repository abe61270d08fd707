# DDS benchmark programs (not tests): they need a running channel_shaper and take seconds to minutes.
#   dds_feed           publishes <prefix>/master_state (and env_estimate) at a fixed rate
#   dds_latency_bench  one-way latency of a direct DDS hop and of the hop through channel_shaper at zero delay
# bench/shaper_memory.sh uses dds_feed to measure the shaper's peak memory with a 200 s delay.
if(TARGET channel_shaper)
  add_executable(dds_feed feed_main.cpp)
  target_link_libraries(dds_feed PRIVATE teleop_dds teleop_msgs teleop_runtime teleop_cli)

  add_executable(dds_latency_bench latency_bench_main.cpp)
  target_link_libraries(dds_latency_bench PRIVATE teleop_dds teleop_msgs teleop_runtime nlohmann_json::nlohmann_json teleop_cli)
  target_compile_definitions(dds_latency_bench PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             CHANNEL_SHAPER_EXE="$<TARGET_FILE:channel_shaper>" DDS_FEED_EXE="$<TARGET_FILE:dds_feed>")
  add_dependencies(dds_latency_bench channel_shaper dds_feed)
endif()
