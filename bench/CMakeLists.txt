# Benchmarks print figures; they are never timed assertions in tests.
# The source dir finds helper scripts (bench/open3d_thesis.py); the shared dir the real plants.
get_filename_component(PHENOARM_BENCH_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "_" "-" exe ${name})
  add_executable(${exe} ${src})
  target_link_libraries(${exe} PRIVATE phenoarm_devices phenoarm_core phenoarm_warnings)
  if(TARGET phenoarm_calibration)
    target_link_libraries(${exe} PRIVATE phenoarm_calibration)
  endif()
  target_compile_definitions(${exe} PRIVATE PHENOARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            PHENOARM_SHARED_DIR="${PHENOARM_BENCH_SHARED_DIR}")
endforeach()
