# teleop_sim_lib: the in-process closed loop (master, delay channel, slave) and its reporting.
# teleop_sim: the command-line simulator.
file(GLOB TELEOP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(teleop_sim_lib STATIC ${TELEOP_SIM_SOURCES})
target_include_directories(teleop_sim_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(teleop_sim_lib PUBLIC teleop_core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/teleop_sim_main.cpp)
  # teleop_sim: a lean load path (common/CMakeLists.txt, TELEOP_LEAN_STARTUP): yaml-cpp linked in, no
  # urdfdom; a URDF arm makes it exec teleop_sim_urdf (the same main with urdfdom,
  # libstdc++.so), which is built with it.
  # The main, compiled once for both programs (teleop_sim and teleop_sim_urdf differ only in what they link).
  add_library(teleop_sim_main OBJECT teleop_sim_main.cpp)
  target_link_libraries(teleop_sim_main PRIVATE teleop_sim_lib teleop_cli)
  add_executable(teleop_sim $<TARGET_OBJECTS:teleop_sim_main>)
  target_link_libraries(teleop_sim PRIVATE teleop_sim_lib teleop_cli)
  set_target_properties(teleop_sim PROPERTIES TELEOP_LEAN_STARTUP ON)
  # Linked as a static PIE where the toolchain can (libc.a): no loader, no shared objects to map and
  # relocate (a 10 ms run: 213 -> 176 page faults, 3.63 M -> 3.46 M instructions); ASLR is kept.
  # Otherwise libc and libm are shared, libstdc++ and libgcc static (--as-needed keeps libstdc++.so out).
  include(CheckLinkerFlag)
  check_linker_flag(CXX -static-pie TELEOP_SIM_STATIC_PIE)
  if(TELEOP_SIM_STATIC_PIE)
    target_link_options(teleop_sim PRIVATE -static-pie)
  else()
    target_link_options(teleop_sim PRIVATE -static-libstdc++ -static-libgcc -Wl,--as-needed)
  endif()
  add_executable(teleop_sim_urdf $<TARGET_OBJECTS:teleop_sim_main>)
  target_link_libraries(teleop_sim_urdf PRIVATE teleop_sim_lib teleop_cli)
  add_dependencies(teleop_sim teleop_sim_urdf)
  # Place the binaries at build/sim/ (the README and launch scripts use build/sim/teleop_sim).
endif()
