# Wire types (teleop_msgs.idl) -> generated C in ${CMAKE_CURRENT_BINARY_DIR}, compiled once into
# the STATIC library teleop_msgs (shared/notes/cyclonedds-0.10.md section 1: the generated .c must be
# compiled as C, and wrapping the INTERFACE target in one static lib avoids duplicate descriptors).
idlc_generate(TARGET teleop_msgs_idl
              FILES ${CMAKE_CURRENT_SOURCE_DIR}/teleop_msgs.idl
              WARNINGS no-implicit-extensibility)

add_library(teleop_msgs STATIC)
target_link_libraries(teleop_msgs PRIVATE teleop_msgs_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(teleop_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
