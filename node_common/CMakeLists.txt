# teleop_node: what master_node, slave_node and fake_arm_driver share on the DDS side (channel_shaper
# uses only open_participant, the secure DDS profile): topic names,
# QoS, the DDS proxy of an external arm driver (DdsArmDriver), command-line options, logging and
# the node run itself (run_node<Traits>). Added by master_node/CMakeLists.txt; guarded.
if(TARGET teleop_node)
  return()
endif()
file(GLOB TELEOP_NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(teleop_node STATIC ${TELEOP_NODE_SOURCES})
target_include_directories(teleop_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(teleop_node PUBLIC teleop_runtime teleop_core teleop_dds teleop_msgs teleop_cli
                      spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)
