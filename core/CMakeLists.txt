# Qt-free, VTK-free core: types, session store, cloud processing, traits.
# The trait database (core/trait_store*.cpp) uses the SQLite C API ...
find_package(SQLite3 REQUIRED)
# ... and, for a trait database shared by several stations, libpq (core/pg_connection.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(libpq REQUIRED IMPORTED_TARGET GLOBAL libpq)

file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(phenoarm_core STATIC ${core_sources})
target_include_directories(phenoarm_core PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(phenoarm_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(phenoarm_core PUBLIC PHENOARM_VERSION="${PROJECT_VERSION}")
target_link_libraries(phenoarm_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE phenoarm_warnings ${PCL_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs SQLite::SQLite3
          PkgConfig::libpq)
