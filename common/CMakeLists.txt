# The core library in two parts (issue 8, ../shared/notes/style.md):
# - teleop_math: the control core's math, depending on Eigen only: types.hpp, joint_count.hpp, model/ (not the
#   URDF loader), control/, delay/, the plant's pieces (arm_driver, disturbance, environment,
#   human_operator, plant_params) and util/ (not cli.hpp). No YAML, JSON, logging, URDF parsing or
#   config headers (checked: the test math.includes_only_math, cmake/check_math_includes.cmake).
# - teleop_core: the experiment part on top of it: config/ (yaml-cpp), io/ (CSV), report/
#   (nlohmann), model/urdf_chain (urdfdom), plant/arm_from_config and simulated_arm (built from
#   the config), system/ (the loop cores' wiring). The old name, so every other CMakeLists links
#   it unchanged and gets both parts.
# Pure computation in both: no DDS, no clocks inside the math.
set(TELEOP_INC ${CMAKE_CURRENT_SOURCE_DIR}/include/teleop)
set(TELEOP_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Experiment files inside the math folders.
set(TELEOP_EXPERIMENT_IN_MATH_DIRS
    ${TELEOP_INC}/model/urdf_chain.hpp ${TELEOP_SRC}/model/urdf_chain.cpp
    ${TELEOP_INC}/plant/arm_from_config.hpp ${TELEOP_SRC}/plant/arm_from_config.cpp
    ${TELEOP_INC}/plant/simulated_arm.hpp ${TELEOP_SRC}/plant/simulated_arm.cpp
    ${TELEOP_INC}/util/cli.hpp)
file(GLOB_RECURSE TELEOP_MATH_FILES CONFIGURE_DEPENDS
     ${TELEOP_INC}/model/*.hpp ${TELEOP_INC}/control/*.hpp ${TELEOP_INC}/delay/*.hpp ${TELEOP_INC}/plant/*.hpp
     ${TELEOP_INC}/util/*.hpp
     ${TELEOP_SRC}/model/*.[ch]pp ${TELEOP_SRC}/control/*.[ch]pp ${TELEOP_SRC}/delay/*.[ch]pp ${TELEOP_SRC}/plant/*.[ch]pp)
list(APPEND TELEOP_MATH_FILES ${TELEOP_INC}/types.hpp ${TELEOP_INC}/joint_count.hpp)
list(REMOVE_ITEM TELEOP_MATH_FILES ${TELEOP_EXPERIMENT_IN_MATH_DIRS})
set(TELEOP_MATH_SOURCES ${TELEOP_MATH_FILES})
list(FILTER TELEOP_MATH_SOURCES INCLUDE REGEX "\\.cpp$")
add_library(teleop_math STATIC ${TELEOP_MATH_SOURCES})
target_include_directories(teleop_math PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(teleop_math PUBLIC Eigen3::Eigen)
target_compile_definitions(teleop_math PUBLIC EIGEN_MPL2_ONLY)

file(GLOB_RECURSE TELEOP_CORE_SOURCES CONFIGURE_DEPENDS ${TELEOP_SRC}/*.cpp)
list(REMOVE_ITEM TELEOP_CORE_SOURCES ${TELEOP_MATH_SOURCES})
list(FILTER TELEOP_CORE_SOURCES EXCLUDE REGEX "/src/urdf_read/")
add_library(teleop_core STATIC ${TELEOP_CORE_SOURCES})
target_include_directories(teleop_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# No spdlog: nothing in common/ logs (runtime/ and node_common/ link it), and teleop_sim links statically.
target_link_libraries(teleop_core PUBLIC teleop_math nlohmann_json::nlohmann_json)

# urdfdom: load_urdf_chain (teleop/model/urdf_chain.hpp) reads URDF files through read_urdf_record
# (src/urdf_read/), defined twice:
# - teleop_urdf_direct: urdfdom linked into the program (loaded at startup with console_bridge, tinyxml);
# - teleop_urdf_reexec: no urdfdom; on the first URDF arm the process execs <program>_urdf, the same
#   program built with teleop_urdf_direct, with the same arguments.
# A program with the target property TELEOP_LEAN_STARTUP ON gets the re-exec and yaml-cpp's static
# archive, and links libstdc++ and libgcc statically (sim/CMakeLists.txt: teleop_sim, whose NEEDED list is
# then libm, libc and ld-linux; the figures in its commits); every other one the direct reader and
# libyaml-cpp.so.
find_package(urdfdom REQUIRED CONFIG)
set(TELEOP_URDF_READ ${TELEOP_SRC}/urdf_read)
add_library(teleop_urdf_direct STATIC ${TELEOP_URDF_READ}/read_urdfdom.cpp)
target_include_directories(teleop_urdf_direct PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(teleop_urdf_direct PRIVATE ${urdfdom_LIBRARIES})
add_library(teleop_urdf_reexec STATIC ${TELEOP_URDF_READ}/read_reexec.cpp)
# yaml-cpp's static archive (Debian's libyaml-cpp-dev ships it); without it, the shared library.
find_library(TELEOP_YAML_CPP_ARCHIVE NAMES libyaml-cpp.a)
if(TELEOP_YAML_CPP_ARCHIVE)
  add_library(teleop_yaml_cpp_static STATIC IMPORTED)
  set_target_properties(teleop_yaml_cpp_static PROPERTIES IMPORTED_LOCATION ${TELEOP_YAML_CPP_ARCHIVE}
                        INTERFACE_INCLUDE_DIRECTORIES "$<TARGET_PROPERTY:yaml-cpp,INTERFACE_INCLUDE_DIRECTORIES>")
else()
  add_library(teleop_yaml_cpp_static INTERFACE)
  target_link_libraries(teleop_yaml_cpp_static INTERFACE yaml-cpp)
endif()
set(TELEOP_LEAN "$<BOOL:$<TARGET_PROPERTY:TELEOP_LEAN_STARTUP>>")
target_link_libraries(teleop_core PUBLIC "$<IF:${TELEOP_LEAN},teleop_yaml_cpp_static,yaml-cpp>"
                                         "$<IF:${TELEOP_LEAN},teleop_urdf_reexec,teleop_urdf_direct>")

# The check: every math file includes only the standard library, Eigen and other math files.
string(REPLACE ";" "|" TELEOP_MATH_FILES_ARG "${TELEOP_MATH_FILES}")
add_test(NAME math.includes_only_math
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_ROOT=${CMAKE_CURRENT_SOURCE_DIR}/include "-DFILES=${TELEOP_MATH_FILES_ARG}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_math_includes.cmake)
set_tests_properties(math.includes_only_math PROPERTIES LABELS unit)
# The check fails on a file that includes yaml-cpp and the config (cmake/testdata/bad_math.hpp).
add_test(NAME math.check_rejects_experiment_includes
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_ROOT=${CMAKE_CURRENT_SOURCE_DIR}/include
                 -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/cmake/testdata/bad_math.hpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_math_includes.cmake)
set_tests_properties(math.check_rejects_experiment_includes PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "bad_math.hpp:4: #include <yaml-cpp/yaml.h>.*bad_math.hpp:5: #include \"teleop/config/experiment_config.hpp\".*2 include")

# teleop_cli: the command-line helper every program's main uses (teleop/util/cli.hpp over
# CLI11, and the exit-code table teleop/exit_codes.hpp). Header-only.
add_library(teleop_cli INTERFACE)
target_include_directories(teleop_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(teleop_cli INTERFACE CLI11::CLI11)
