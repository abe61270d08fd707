# channel_shaper: relays the raw data topics of the configured controller.type (arc:
# <prefix>/master_state and <prefix>/env_estimate; README.md lists every type's) to their *_delayed
# topics through a DelayLine each (the communication channel T1/T2 of 2.8, with loss).
file(GLOB SHAPER_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER SHAPER_LIB_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(channel_shaper_lib STATIC ${SHAPER_LIB_SOURCES})
target_include_directories(channel_shaper_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# teleop_node: open_participant (the secure DDS profile) and the UDP receive buffer report only.
target_link_libraries(channel_shaper_lib PUBLIC teleop_core teleop_dds teleop_node teleop_msgs nlohmann_json::nlohmann_json
                      Threads::Threads)

add_executable(channel_shaper src/main.cpp)
target_link_libraries(channel_shaper PRIVATE channel_shaper_lib teleop_cli)
