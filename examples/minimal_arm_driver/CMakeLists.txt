# minimal_arm_driver: an external arm driver in plain C (Cyclone DDS C API + idlc's C types), the
# file a lab copies to drive a real arm (README.md in this folder). Built with the project (from the
# top-level CMakeLists.txt) or on its own, as a lab's copy would be:
#   cmake -S examples/minimal_arm_driver -B build-driver -DTELEOP_IDL=/path/to/teleop_msgs.idl
# It links nothing of the project but the IDL, which every peer must share.
cmake_minimum_required(VERSION 3.16)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)  # on its own
  project(minimal_arm_driver LANGUAGES C)               # C: idlc generates C (no C++ needed)
  set(CMAKE_C_STANDARD 11)
  find_package(CycloneDDS 0.10 REQUIRED)
endif()
set(TELEOP_IDL ${CMAKE_CURRENT_SOURCE_DIR}/../../idl/teleop_msgs.idl CACHE FILEPATH "the runtime's teleop_msgs.idl")
if(NOT EXISTS ${TELEOP_IDL})
  message(FATAL_ERROR "minimal_arm_driver: TELEOP_IDL=${TELEOP_IDL} does not exist; pass -DTELEOP_IDL=<the runtime's idl/teleop_msgs.idl>")
endif()

idlc_generate(TARGET minimal_arm_driver_idl FILES ${TELEOP_IDL} WARNINGS no-implicit-extensibility)
add_executable(minimal_arm_driver minimal_arm_driver.c)
target_link_libraries(minimal_arm_driver PRIVATE minimal_arm_driver_idl CycloneDDS::ddsc m)
target_compile_options(minimal_arm_driver PRIVATE -Wall -Wextra -Wpedantic)
