# The libgphoto2 DSLR backend (devices/dslr/gphoto2_dslr.cpp). Include from
# devices/CMakeLists.txt after phenoarm_devices is defined:
#   include(${CMAKE_CURRENT_SOURCE_DIR}/dslr/gphoto2.cmake)
# Without it (or without libgphoto2-dev) the file builds as a stub whose open() reports
# Unsupported, so calling code never needs an #ifdef.
option(PHENOARM_WITH_GPHOTO2 "Build the libgphoto2 DSLR backend when libgphoto2-dev is found" ON)
if(PHENOARM_WITH_GPHOTO2)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(GPHOTO2 QUIET IMPORTED_TARGET libgphoto2>=2.5)
  endif()
  if(GPHOTO2_FOUND)
    message(STATUS "DSLR: libgphoto2 ${GPHOTO2_VERSION} found, building the gphoto2 backend")
    set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/gphoto2_dslr.cpp
      PROPERTIES COMPILE_DEFINITIONS PHENOARM_HAVE_GPHOTO2=1)
    target_link_libraries(phenoarm_devices PRIVATE PkgConfig::GPHOTO2)
  else()
    message(STATUS "DSLR: libgphoto2-dev not found, gphoto2 backend disabled")
  endif()
endif()
