# fake_arm_driver: a stand-in external arm driver process (SimulatedArm over DDS), the other end
# of DdsArmDriver. Added by master_node/CMakeLists.txt (guarded).
if(TARGET fake_arm_driver)
  return()
endif()
add_executable(fake_arm_driver fake_arm_driver.cpp driver_run.cpp)
target_link_libraries(fake_arm_driver PRIVATE teleop_node)
# One place for the binary whichever CMakeLists added this directory (launch_scripts/run.sh uses it).
set_target_properties(fake_arm_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fake_arm_driver)
