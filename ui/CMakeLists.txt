# Qt6 widgets and the VTK 3D view (our own QOpenGLWidget bridge: Debian's VTK Qt module is Qt5).
# Qt6 is found in the top-level CMakeLists.txt.
set(CMAKE_AUTOMOC ON)
file(GLOB ui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(phenoarm_ui STATIC ${ui_sources})
target_link_libraries(phenoarm_ui
  PUBLIC phenoarm_calibration phenoarm_core phenoarm_devices Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets Qt6::Charts Qt6::Concurrent ${VTK_LIBRARIES}
  PRIVATE phenoarm_warnings)
# The demo plant queue of the simulation mode (ui/simulation_mode.cpp).
qt_add_resources(phenoarm_ui "demo_queue" PREFIX "/phenoarm" BASE ${PROJECT_SOURCE_DIR}/resources
  FILES ${PROJECT_SOURCE_DIR}/resources/demo_queue.csv)
# The built-in leaf diagnosis model (scripts/train_builtin_model.sh writes it).
qt_add_resources(phenoarm_ui "diagnosis_model" PREFIX "/phenoarm" BASE ${PROJECT_SOURCE_DIR}/resources
  FILES ${PROJECT_SOURCE_DIR}/resources/diagnosis/sim_leaf_model.json)
# The VTK object factories (OpenGL2 renderer, interaction styles) register from the TUs
# that include VTK headers; doing it here makes every program that links the view render,
# even one whose own sources include no VTK header (a black view otherwise).
vtk_module_autoinit(TARGETS phenoarm_ui MODULES ${VTK_LIBRARIES})
