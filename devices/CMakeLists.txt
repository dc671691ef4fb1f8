# Device interfaces and the sim/replay backends, the simulated world (Qt-free).
file(GLOB_RECURSE devices_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phenoarm_devices STATIC ${devices_sources})
target_link_libraries(phenoarm_devices PUBLIC phenoarm_core Threads::Threads PRIVATE phenoarm_warnings)
include(${CMAKE_CURRENT_SOURCE_DIR}/dslr/gphoto2.cmake)
