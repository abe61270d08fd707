# arm_gains: the gain procedure of docs/arms/panda.md (<build>/tools/arm_gains_bin, run by tools/arm_gains).
# The procedure (gains.cpp) is math only (teleop_math); the program reads the config (teleop_core).
add_library(teleop_arm_gains STATIC gains.cpp)
target_include_directories(teleop_arm_gains PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_arm_gains PUBLIC teleop_math)
add_executable(arm_gains main.cpp)
target_link_libraries(arm_gains PRIVATE teleop_arm_gains teleop_core teleop_cli)
set_target_properties(arm_gains PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
