# teleop_core: the control core shared by the simulator and the DDS nodes.
# Pure computation: no DDS, no clocks inside the math. I/O helpers (config, CSV) live in src/io.
file(GLOB_RECURSE TELEOP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(teleop_core STATIC ${TELEOP_CORE_SOURCES})
target_include_directories(teleop_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# urdfdom: load_urdf_chain (teleop/model/urdf_chain.hpp) parses arm models.
find_package(urdfdom REQUIRED CONFIG)
target_link_libraries(teleop_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)
target_include_directories(teleop_core PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(teleop_core PRIVATE ${urdfdom_LIBRARIES})
target_compile_definitions(teleop_core PUBLIC EIGEN_MPL2_ONLY)

# teleop_cli: the command-line helper every program's main uses (teleop/util/cli.hpp over
# CLI11, and the exit-code table teleop/exit_codes.hpp). Header-only.
add_library(teleop_cli INTERFACE)
target_include_directories(teleop_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(teleop_cli INTERFACE CLI11::CLI11)
