# driver_args: examples/minimal_arm_driver's options from an experiment config (<build>/tools/driver_args,
# run by tools/driver_args).
add_executable(driver_args main.cpp)
target_link_libraries(driver_args PRIVATE teleop_core teleop_cli)
set_target_properties(driver_args PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
