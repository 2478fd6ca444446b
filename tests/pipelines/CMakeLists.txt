# End-to-end tests drive the utexgen binary as a user does.
utexgen_add_test(utexgen_end_to_end_tests SOURCES end_to_end_test.cpp LIBS utexgen_scene nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO Eigen3::Eigen)
target_compile_definitions(utexgen_end_to_end_tests PRIVATE UTEXGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(utexgen_end_to_end_tests utexgen)
set_tests_properties(utexgen_end_to_end_tests PROPERTIES TIMEOUT 900)

# The same survey from COLMAP, NVM, Bundler and an OpenDroneMap project: the same photo per face.
utexgen_add_test(utexgen_camera_format_tests SOURCES camera_formats_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(utexgen_camera_format_tests PRIVATE UTEXGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(utexgen_camera_format_tests utexgen)
set_tests_properties(utexgen_camera_format_tests PROPERTIES TIMEOUT 900)

# Faults a long run meets (file-size limits, read-only and locked folders, kill -9, damaged
# caches), through the utexgen binary on the tiny synthetic survey.
utexgen_add_test(utexgen_fault_tests SOURCES faults_test.cpp fault_harness.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(utexgen_fault_tests PRIVATE UTEXGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(utexgen_fault_tests utexgen)
set_tests_properties(utexgen_fault_tests PROPERTIES TIMEOUT 900)
# `utexgen view`'s server over loopback sockets: hostile targets and hosts, links, slow clients,
# many connections, a large file, Ctrl-C under load.
utexgen_add_test(utexgen_view_server_tests SOURCES view_server_test.cpp view_process.cpp loopback_http.cpp fault_harness.cpp
                 LIBS Threads::Threads)
add_dependencies(utexgen_view_server_tests utexgen)
set_tests_properties(utexgen_view_server_tests PROPERTIES TIMEOUT 600)
# The run's tileset in CesiumJS (npm's cesium, which CI does not have: skipped there; installed by
# `scripts/setup --with-cesium`), in headless Chromium: every content drawn, no console error.
set(UTEXGEN_CESIUM_DIR "${PROJECT_SOURCE_DIR}/build/npm/node_modules/cesium" CACHE PATH "npm's cesium package, for the CesiumJS test")
add_test(NAME utexgen_cesium_tileset_test
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/viewer/cesium_tileset_test.py $<TARGET_FILE:utexgen> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cesium_tileset ${UTEXGEN_CESIUM_DIR})
set_tests_properties(utexgen_cesium_tileset_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
add_test(NAME utexgen_errors_doc_current
         COMMAND ${CMAKE_COMMAND} -DTESTS=${CMAKE_CURRENT_SOURCE_DIR}/faults_test.cpp -DDOC=${PROJECT_SOURCE_DIR}/docs/errors.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/errors_doc_test.cmake)

# A run over three MPI ranks on this machine against one process, a killed job, an interrupted rank.
if(UTEXGEN_MPI)
  utexgen_add_test(utexgen_distributed_run_tests SOURCES distributed_test.cpp fault_harness.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(utexgen_distributed_run_tests PRIVATE
    UTEXGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" UTEXGEN_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(utexgen_distributed_run_tests utexgen)
  set_tests_properties(utexgen_distributed_run_tests PROPERTIES TIMEOUT 600)
endif()
