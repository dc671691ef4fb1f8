# Composition roots.
add_executable(phenoarm-cli ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
file(GLOB cli_commands CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/command_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/args.cpp)
target_sources(phenoarm-cli PRIVATE ${cli_commands})
target_link_libraries(phenoarm-cli PRIVATE phenoarm_devices phenoarm_core phenoarm_warnings)

if(PHENOARM_BUILD_GUI)
  add_executable(phenoarm ${CMAKE_CURRENT_SOURCE_DIR}/gui/main.cpp)
  target_link_libraries(phenoarm PRIVATE phenoarm_ui phenoarm_warnings)
  vtk_module_autoinit(TARGETS phenoarm MODULES ${VTK_LIBRARIES})
endif()
