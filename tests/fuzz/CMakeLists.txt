# libFuzzer targets, a project of their own built with clang (tests/fuzz/run_fuzz.sh):
#   fuzz_config        the YAML config loader from text, with --set overrides (common/src/config)
#   fuzz_csv           the CSV reader, the loader's checks on it and the trace delay process
#   fuzz_sample_check  the wire-sample validation and the Inbox (runtime/sample_check, inbox)
# Only the few sources the targets need are compiled, with ASan and UBSan (no recovery).
cmake_minimum_required(VERSION 3.16)
project(teleop_fuzz CXX)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): CXX=clang++ cmake -S tests/fuzz -B <dir>")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED CONFIG)

get_filename_component(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(SAN -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-O1 -g ${SAN})
add_link_options(${SAN})
include_directories(${ROOT}/common/include ${ROOT}/runtime/include)

file(GLOB CONFIG_SOURCES ${ROOT}/common/src/config/*.cpp)
file(GLOB DELAY_SOURCES ${ROOT}/common/src/delay/*.cpp)
# The loader sizes lists by the arm model (config/arm_size: a urdf arm's chain and base parameters).
file(GLOB MODEL_SOURCES ${ROOT}/common/src/model/*.cpp)
# urdf_chain.cpp reads the file through read_urdf_record: the urdfdom one (common/src/urdf_read).
list(APPEND MODEL_SOURCES ${ROOT}/common/src/urdf_read/read_urdfdom.cpp)
# The core's parsing code; -fsanitize=fuzzer-no-link would be enough, the targets link libFuzzer.
add_library(fuzz_core STATIC ${CONFIG_SOURCES} ${DELAY_SOURCES} ${MODEL_SOURCES} ${ROOT}/common/src/io/csv_table.cpp)
target_compile_options(fuzz_core PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(fuzz_core PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(fuzz_core PUBLIC yaml-cpp Eigen3::Eigen ${urdfdom_LIBRARIES})

add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE fuzz_core)
add_executable(fuzz_csv fuzz_csv.cpp)
target_link_libraries(fuzz_csv PRIVATE fuzz_core)
add_executable(fuzz_sample_check fuzz_sample_check.cpp ${ROOT}/runtime/src/sample_check.cpp)
