# merge_summaries: merges the summaries of master_node, slave_node and channel_shaper into the
# simulator's summary layout and prints the simulator's result table. Pure JSON (no DDS):
# library teleop_merge (tested in tests/runtime) + the command-line tool, placed at
# <build>/tools/merge_summaries. Added by master_node/CMakeLists.txt (guarded).
if(TARGET merge_summaries)
  return()
endif()
add_library(teleop_merge STATIC merge.cpp release_log.cpp)
target_include_directories(teleop_merge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_merge PUBLIC teleop_sim_lib nlohmann_json::nlohmann_json)

add_executable(merge_summaries main.cpp)
target_link_libraries(merge_summaries PRIVATE teleop_merge teleop_cli)
set_target_properties(merge_summaries PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
