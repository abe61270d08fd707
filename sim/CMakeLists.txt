# teleop_sim_lib: the in-process closed loop (master, delay channel, slave) and its reporting.
# teleop_sim: the command-line simulator.
file(GLOB TELEOP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(teleop_sim_lib STATIC ${TELEOP_SIM_SOURCES})
target_include_directories(teleop_sim_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(teleop_sim_lib PUBLIC teleop_core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/teleop_sim_main.cpp)
  add_executable(teleop_sim teleop_sim_main.cpp)
  target_link_libraries(teleop_sim PRIVATE teleop_sim_lib teleop_cli)
  # A lean load path (common/CMakeLists.txt): yaml-cpp static, urdfdom in the plugin beside the binary.
  set_target_properties(teleop_sim PROPERTIES TELEOP_LEAN_STARTUP ON)
  set_target_properties(teleop_urdf_reader PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_dependencies(teleop_sim teleop_urdf_reader)
  # Place the binary at build/sim/teleop_sim (the README and launch scripts use that path).
endif()
