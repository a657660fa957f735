# The wire types (idl/*.idl: ROS 2 layouts and names, and tandem_msgs), compiled by Cyclone's
# idlc into C (type support + topic descriptors) in one static library. The generated headers
# (sensor_msgs.h, ...) land in this directory's build folder. Final extensibility: plain XCDR1,
# what ROS 2 puts on the wire.
file(GLOB TANDEM_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl)
idlc_generate(TARGET tandem_idl_sources FILES ${TANDEM_IDL_FILES}
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl DEFAULT_EXTENSIBILITY final)
add_library(tandem_wire_types STATIC)
# PRIVATE: the generated sources are compiled here once, not into every consumer.
target_link_libraries(tandem_wire_types PRIVATE tandem_idl_sources PUBLIC CycloneDDS::ddsc)
target_include_directories(tandem_wire_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
