# master_node. This file also adds the directories the nodes share (each guarded against a
# second add, so the top-level list may add them too): runtime (teleop_runtime, no DDS),
# node_common (teleop_node), fake_arm_driver and tools/merge_summaries_src.
get_filename_component(TELEOP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
foreach(dep runtime node_common fake_arm_driver tools/merge_summaries_src)
  if(EXISTS ${TELEOP_ROOT}/${dep}/CMakeLists.txt)
    string(REPLACE "/" "_" dep_bin ${dep})
    add_subdirectory(${TELEOP_ROOT}/${dep} ${CMAKE_CURRENT_BINARY_DIR}/_deps/${dep_bin})
  endif()
endforeach()

add_executable(master_node master_node.cpp)
target_include_directories(master_node PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(master_node PRIVATE teleop_node)
