# One test executable per top-level module; files mirror the source tree.
find_package(GTest REQUIRED)
include(GoogleTest)

# Where the read-only shared data lives (../shared beside the checkout); tests skip without it.
get_filename_component(PHENOARM_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)

function(phenoarm_test_suite name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main phenoarm_warnings)
  target_compile_definitions(${name} PRIVATE PHENOARM_SHARED_DIR="${PHENOARM_SHARED_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# The core's filtering tests measure against simulated sessions, hence the simulator.
phenoarm_test_suite(test_core core phenoarm_devices phenoarm_core)
# The trait store's crash test drives SQLite directly (a VFS that dies mid-write).
find_package(SQLite3 REQUIRED)
target_link_libraries(test_core PRIVATE SQLite::SQLite3)
# ... and the PostgreSQL tests look behind the store's back with libpq (core/pg_connection.h).
target_link_libraries(test_core PRIVATE PkgConfig::libpq)
phenoarm_test_suite(test_devices devices phenoarm_devices phenoarm_core)
phenoarm_test_suite(test_calibration calibration phenoarm_calibration phenoarm_devices phenoarm_core)
if(PHENOARM_BUILD_GUI)
  phenoarm_test_suite(test_ui ui phenoarm_ui)
  if(TARGET test_ui)
    # QSignalSpy and QTest drive the real widgets under Xvfb.
    find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
    target_link_libraries(test_ui PRIVATE Qt6::Test)
    vtk_module_autoinit(TARGETS test_ui MODULES ${VTK_LIBRARIES})
  endif()
endif()

# traits.json records every pipeline parameter through generated code: it must be current.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME PipelineParamsJsonUpToDate
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/gen_pipeline_params_json.py --check)

# The command line, end to end (simulate, process, export, evaluate, bad input).
add_test(NAME CliEndToEnd COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_end_to_end.sh $<TARGET_FILE:phenoarm-cli>)
set_tests_properties(CliEndToEnd PROPERTIES TIMEOUT 300)

# The trait database from the command line (db import twice, db export equals export, bad input).
add_test(NAME CliDb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_db.sh $<TARGET_FILE:phenoarm-cli>)
set_tests_properties(CliDb PROPERTIES TIMEOUT 300)

# Batch statistics and the effect test from the command line (known effect, refusals).
add_test(NAME CliStats COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_stats.sh $<TARGET_FILE:phenoarm-cli>)
set_tests_properties(CliStats PROPERTIES TIMEOUT 60)

# Leaf diagnosis from the command line (simulate-leaves, train, diagnose held-out plants, refusals).
add_test(NAME CliDiagnosis COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_diagnosis.sh $<TARGET_FILE:phenoarm-cli>)
set_tests_properties(CliDiagnosis PROPERTIES TIMEOUT 180)

# Acquisition against melfa-sim on loopback (acquire, process, alarm mid-sequence, bad input).
add_test(NAME CliAcquire COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_acquire.sh
         $<TARGET_FILE:phenoarm-cli> $<TARGET_FILE:melfa-sim>)
set_tests_properties(CliAcquire PROPERTIES TIMEOUT 120)

# Leaf imaging and session diagnosis against melfa-sim (image-leaves, diagnose SESSION, refusals).
add_test(NAME CliLeafImaging COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_leaf_imaging.sh
         $<TARGET_FILE:phenoarm-cli> $<TARGET_FILE:melfa-sim>)
set_tests_properties(CliLeafImaging PROPERTIES TIMEOUT 300)

# Training from sessions and the diagnosis against ELISA results (train --sessions,
# evaluate-diagnosis from traits.json and with --model, refusals), against melfa-sim.
add_test(NAME CliEvaluateDiagnosis COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_evaluate_diagnosis.sh
         $<TARGET_FILE:phenoarm-cli> $<TARGET_FILE:melfa-sim>)
set_tests_properties(CliEvaluateDiagnosis PROPERTIES TIMEOUT 300)

# DSLR hand-eye calibration against melfa-sim (known mounting recovered, refusals, arm alarm).
add_test(NAME CliCalibrate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_calibrate.sh
         $<TARGET_FILE:phenoarm-cli> $<TARGET_FILE:melfa-sim>)
set_tests_properties(CliCalibrate PROPERTIES TIMEOUT 120)

# ToF hand-eye calibration against melfa-sim (known mounting recovered, refusals, arm alarm).
add_test(NAME CliCalibrateTof COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_calibrate_tof.sh
         $<TARGET_FILE:phenoarm-cli> $<TARGET_FILE:melfa-sim>)
set_tests_properties(CliCalibrateTof PROPERTIES TIMEOUT 180)

# The trait store on a real PostgreSQL server: tests/core/postgres_fixture.sh starts a private
# one on 127.0.0.1 (a free port; its URI in a file in the build tree), the store's tests and
# 'phenoarm-cli db' run against it, and it is stopped and removed afterwards. Without the
# server programs (Debian's postgresql) the PostgreSQL tests in test_core report "skipped".
file(GLOB phenoarm_pg_ctl /usr/lib/postgresql/*/bin/pg_ctl)
if(phenoarm_pg_ctl)
  list(SORT phenoarm_pg_ctl COMPARE NATURAL)
  list(GET phenoarm_pg_ctl -1 phenoarm_pg_ctl)
  get_filename_component(phenoarm_pg_bin ${phenoarm_pg_ctl} DIRECTORY)
  set(pg_fixture bash ${CMAKE_CURRENT_SOURCE_DIR}/core/postgres_fixture.sh)
  set(pg_state ${CMAKE_CURRENT_BINARY_DIR}/postgres_fixture)
  add_test(NAME PostgresServerStart COMMAND ${pg_fixture} start ${pg_state})
  add_test(NAME PostgresServerStop COMMAND ${pg_fixture} stop ${pg_state})
  set_tests_properties(PostgresServerStart PROPERTIES FIXTURES_SETUP PostgresServer TIMEOUT 120
                       ENVIRONMENT PHENOARM_PG_BIN=${phenoarm_pg_bin})
  set_tests_properties(PostgresServerStop PROPERTIES FIXTURES_CLEANUP PostgresServer TIMEOUT 60
                       ENVIRONMENT PHENOARM_PG_BIN=${phenoarm_pg_bin})
  # Under the fixture nothing may skip: a skipped test here means the URI did not arrive.
  add_test(NAME TraitStorePostgresServer
           COMMAND ${pg_fixture} exec ${pg_state} $<TARGET_FILE:test_core>
                   --gtest_filter=TraitStoreBackends.*:TraitStorePostgres.*)
  add_test(NAME CliDbPostgresServer
           COMMAND ${pg_fixture} exec ${pg_state} bash
                   ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_db_postgres.sh $<TARGET_FILE:phenoarm-cli>)
  set_tests_properties(TraitStorePostgresServer CliDbPostgresServer PROPERTIES
                       FIXTURES_REQUIRED PostgresServer TIMEOUT 300
                       FAIL_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()

# Leaf probing from the command line against melfa-sim (refusals, a probe of a reachable leaf).
add_test(NAME CliProbe COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/test_cli_probe.sh
         $<TARGET_FILE:phenoarm-cli> $<TARGET_FILE:melfa-sim>)
set_tests_properties(CliProbe PROPERTIES TIMEOUT 120)
