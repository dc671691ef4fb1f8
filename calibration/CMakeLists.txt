# Hand-eye calibration and the calibration store (Qt-free).
# calib3d: calibrateCamera, solvePnP, calibrateHandEye, findChessboardCorners.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
file(GLOB calib_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(calib_sources)
  add_library(phenoarm_calibration STATIC ${calib_sources})
  target_include_directories(phenoarm_calibration SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  # phenoarm_devices: the calibration run (calibration_session) drives the arm and the simulated
  # sensors; devices never links calibration, so there is no cycle.
  target_link_libraries(phenoarm_calibration PUBLIC phenoarm_devices phenoarm_core ${OpenCV_LIBS} PRIVATE phenoarm_warnings)
endif()
