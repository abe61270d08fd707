# teleop_dds: a thin RAII C++17 layer over the Cyclone DDS C API (headers in include/teleop/dds).
file(GLOB TELEOP_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(teleop_dds STATIC ${TELEOP_DDS_SOURCES})
target_include_directories(teleop_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The topic-name rule shared with the config check (header only: teleop/util/topic_name_rule.hpp).
target_include_directories(teleop_dds PRIVATE ${PROJECT_SOURCE_DIR}/common/include)
target_link_libraries(teleop_dds PUBLIC CycloneDDS::ddsc Threads::Threads)
