cmake_minimum_required(VERSION 3.25)
# C is needed: Debian's VTK config looks for MPI with component C.
project(phenoarm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PHENOARM_BUILD_GUI "Build the Qt6/VTK workstation GUI" ON)
option(PHENOARM_BUILD_TESTS "Build the GoogleTest suites" ON)

# Warnings on for our code only; third-party headers are included as SYSTEM.
add_library(phenoarm_warnings INTERFACE)
target_compile_options(phenoarm_warnings INTERFACE -Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# VTK with an explicit Qt-free component list: with no components Debian's VTK
# pulls in its Qt5 modules (see docs/build-notes.md).
if(PHENOARM_BUILD_GUI)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonColor RenderingCore RenderingOpenGL2 RenderingUI
    InteractionStyle RenderingAnnotation RenderingFreeType FiltersSources FiltersCore)
  # Found here, not in ui/, so that Qt's targets are visible to every consumer of
  # phenoarm_ui (its resource object library refers to Qt6::Platform).
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts Concurrent Test)
endif()

# PCLConfig asks for VTK with GUISupportQt, which breaks generation; PCL then
# reuses the VTK targets already found.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search filters segmentation features sample_consensus)
set(CMAKE_DISABLE_FIND_PACKAGE_VTK FALSE)

add_subdirectory(core)
add_subdirectory(calibration)
add_subdirectory(devices)
if(PHENOARM_BUILD_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
add_subdirectory(bench)

if(PHENOARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
