# slave_node. The shared directories are normally added by master_node/CMakeLists.txt already;
# adding them here too (guarded) keeps this file usable on its own.
get_filename_component(TELEOP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
foreach(dep runtime node_common)
  if(EXISTS ${TELEOP_ROOT}/${dep}/CMakeLists.txt)
    add_subdirectory(${TELEOP_ROOT}/${dep} ${CMAKE_CURRENT_BINARY_DIR}/_deps/${dep})
  endif()
endforeach()

add_executable(slave_node slave_node.cpp)
target_include_directories(slave_node PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slave_node PRIVATE teleop_node)
