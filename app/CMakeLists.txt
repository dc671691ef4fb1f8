# Composition roots.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(phenoarm-cli ${cli_sources})
target_link_libraries(phenoarm-cli PRIVATE phenoarm_calibration phenoarm_devices phenoarm_core phenoarm_warnings)

if(PHENOARM_BUILD_GUI)
  add_executable(phenoarm ${CMAKE_CURRENT_SOURCE_DIR}/gui/main.cpp)
  target_link_libraries(phenoarm PRIVATE phenoarm_ui phenoarm_warnings)
  vtk_module_autoinit(TARGETS phenoarm MODULES ${VTK_LIBRARIES})
endif()

# The simulated RV-3SD controller (R-protocol over TCP); Boost.Asio is header-only.
add_executable(melfa-sim ${CMAKE_CURRENT_SOURCE_DIR}/melfa_sim/main.cpp)
target_link_libraries(melfa-sim PRIVATE phenoarm_devices phenoarm_core phenoarm_warnings Threads::Threads)
