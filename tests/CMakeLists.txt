include(GoogleTest)

# Where the real frames live when ../shared is beside the clone; tests that
# need them skip with a reason when it is absent.
get_filename_component(OPENSF_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

add_executable(opensf_tests
  test_params.cpp
  test_presets.cpp
  test_intrinsics.cpp
  test_recording.cpp
  test_sources.cpp
  test_prefetch_record.cpp
  test_segmentation.cpp
  test_contours.cpp
  test_geodesic.cpp
  test_features.cpp
  test_square_morphology.cpp
  test_tracker.cpp
  test_session.cpp
  test_session_state.cpp
  test_pixel_explanation.cpp
  test_support.cpp
  test_synthetic.cpp
  test_fitting.cpp
  test_nearest_body_points.cpp
  test_track_classifier.cpp
  test_hand_crossing.cpp
  test_eval.cpp
  test_faults.cpp
  test_threads.cpp
  test_fuzz_found.cpp
)
target_link_libraries(opensf_tests PRIVATE opensf_core GTest::gtest_main opensf_warnings)
target_compile_definitions(opensf_tests PRIVATE
  OPENSF_SHARED_DIR="${OPENSF_SHARED_DIR}"
  OPENSF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(opensf_tests DISCOVERY_TIMEOUT 60)

# Allocations per frame in steady state (issue #5): a binary of its own, as it
# interposes malloc (the CLI's counter) for everything it runs; under the
# sanitizers, which own malloc, it counts through their allocator hook.
add_executable(opensf_alloc_tests test_allocations.cpp test_support.cpp
  ${PROJECT_SOURCE_DIR}/app/cli/allocation_counter.cpp ${PROJECT_SOURCE_DIR}/app/cli/stage_allocations.cpp)
target_include_directories(opensf_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(opensf_alloc_tests PRIVATE opensf_core GTest::gtest_main opensf_warnings)
target_compile_definitions(opensf_alloc_tests PRIVATE OPENSF_SHARED_DIR="${OPENSF_SHARED_DIR}")
gtest_discover_tests(opensf_alloc_tests DISCOVERY_TIMEOUT 60)

# The CLI end to end: exit codes and one-line errors.
add_test(NAME cli.params_md_is_current
  COMMAND ${CMAKE_COMMAND} -DOPENSF=$<TARGET_FILE:opensf> -DDOC=${PROJECT_SOURCE_DIR}/docs/parameters.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_params_doc.cmake)
add_test(NAME cli.core_is_headless
  COMMAND ${CMAKE_COMMAND} -DCORE=${PROJECT_SOURCE_DIR}/core -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_headless.cmake)

# Google Benchmark micro-benchmarks (./dev bench); never run as tests.
if(OPENSF_BUILD_BENCH)
  add_executable(opensf_bench
    bench/bench_io.cpp
    bench/bench_synthetic.cpp
    bench/bench_tracking.cpp
  )
  target_link_libraries(opensf_bench PRIVATE opensf_core benchmark::benchmark_main opensf_warnings)
  target_compile_definitions(opensf_bench PRIVATE OPENSF_SHARED_DIR="${OPENSF_SHARED_DIR}")
endif()
add_test(NAME cli.end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:opensf> ${OPENSF_SHARED_DIR})
set_tests_properties(cli.end_to_end PROPERTIES TIMEOUT 120)
# kill -9, an unplugged camera and a full disk through `opensf record`.
add_test(NAME cli.faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_faults_test.sh $<TARGET_FILE:opensf>)
set_tests_properties(cli.faults PROPERTIES TIMEOUT 180)

# Device tests without a camera (OpenNI2's Dummy device, libfreenect's fakenect).
add_executable(opensf_device_tests test_devices.cpp test_support.cpp)
target_link_libraries(opensf_device_tests PRIVATE opensf_core opensf::openni2 opensf::freenect GTest::gtest_main
  ${CMAKE_DL_LIBS} opensf_warnings)
target_compile_definitions(opensf_device_tests PRIVATE OPENSF_SHARED_DIR="${OPENSF_SHARED_DIR}")
pkg_get_variable(FREENECT_LIBDIR libfreenect libdir)
add_test(NAME devices.openni COMMAND opensf_device_tests --gtest_filter=OpenNI*:Freenect.*:FreenectNoDevice.*)
add_test(NAME devices.fakenect COMMAND opensf_device_tests --gtest_filter=Fakenect.*)
# OpenNI2's drivers keep state for the life of the process; tests/lsan.supp names them.
set(OPENSF_LSAN "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
set_tests_properties(devices.openni cli.end_to_end PROPERTIES ENVIRONMENT "${OPENSF_LSAN}")
set_tests_properties(devices.fakenect PROPERTIES ENVIRONMENT "LD_LIBRARY_PATH=${FREENECT_LIBDIR}/fakenect;${OPENSF_LSAN}")

# GUI tests: the workbench under X (./dev test provides Xvfb). Each script
# exits 77 (skipped, with the reason) without a display or the real frames.
add_executable(png_stats gui/png_stats.cpp)
target_link_libraries(png_stats PRIVATE opensf::opencv opensf_warnings)
foreach(gui_test smoke script keys robustness record view3d)
  add_test(NAME gui.${gui_test}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gui/${gui_test}_test.sh
            $<TARGET_FILE:opensf-workbench> ${OPENSF_SHARED_DIR} $<TARGET_FILE:png_stats>)
  # One display for all of them: a window that opens takes the keyboard focus,
  # so they never overlap (the key test would type into another window).
  set_tests_properties(gui.${gui_test} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 RESOURCE_LOCK x_display)
endforeach()
