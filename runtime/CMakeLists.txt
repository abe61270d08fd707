# teleop_runtime: real-time utilities of the distributed runtime (no DDS): experiment clock,
# fixed-rate loop, period statistics, stop signals, SPSC ring, telemetry writer thread,
# CPU use, allocation counter, incoming-sample checks, and the per-tick computation of each
# node (MasterLoopCore / SlaveLoopCore: the simulator's step, one side at a time).
# Added by master_node/CMakeLists.txt (or by the top-level list); guarded against a second add.
if(TARGET teleop_runtime)
  return()
endif()
file(GLOB TELEOP_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(teleop_runtime STATIC ${TELEOP_RUNTIME_SOURCES})
target_include_directories(teleop_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(teleop_runtime PUBLIC teleop_core nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)
# Count malloc/calloc/realloc of the armed thread too (alloc_counter.hpp); turn off for builds
# with a sanitizer, which interposes malloc itself.
option(TELEOP_COUNT_MALLOC "Interpose malloc to count the control loop's C allocations (glibc)" ON)
if(TELEOP_COUNT_MALLOC)
  target_compile_definitions(teleop_runtime PRIVATE TELEOP_COUNT_MALLOC)
endif()
