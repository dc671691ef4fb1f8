# Qt6 widgets and the VTK 3D view (our own QOpenGLWidget bridge: Debian's VTK Qt module is Qt5).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets)
set(CMAKE_AUTOMOC ON)
file(GLOB ui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(phenoarm_ui STATIC ${ui_sources})
target_link_libraries(phenoarm_ui
  PUBLIC phenoarm_core phenoarm_devices Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets ${VTK_LIBRARIES}
  PRIVATE phenoarm_warnings)
# The VTK object factories (OpenGL2 renderer, interaction styles) register from the TUs
# that include VTK headers; doing it here makes every program that links the view render,
# even one whose own sources include no VTK header (a black view otherwise).
vtk_module_autoinit(TARGETS phenoarm_ui MODULES ${VTK_LIBRARIES})
