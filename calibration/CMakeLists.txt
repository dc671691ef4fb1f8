# Hand-eye calibration and the calibration store (Qt-free).
file(GLOB calib_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(calib_sources)
  add_library(phenoarm_calibration STATIC ${calib_sources})
  target_link_libraries(phenoarm_calibration PUBLIC phenoarm_core PRIVATE phenoarm_warnings)
endif()
