# opensf_core: the tracking library. No OpenGL, GLFW or ImGui: it runs
# headless in the CLI, the tests and the benchmark.
# The motion clips (assets/motions/*.json) are compiled in, so the binary
# needs no source tree at run time.
file(GLOB OPENSF_MOTION_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/motions/*.json)
set(OPENSF_EMBEDDED_MOTIONS ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_motions.cpp)
add_custom_command(OUTPUT ${OPENSF_EMBEDDED_MOTIONS}
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/assets/motions -DOUT=${OPENSF_EMBEDDED_MOTIONS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/synthetic/embed_files.cmake
  DEPENDS ${OPENSF_MOTION_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/synthetic/embed_files.cmake
  COMMENT "Embedding motion clips"
  VERBATIM)

add_library(opensf_core STATIC
  util/file_util.cpp
  util/square_morphology.cpp
  params/param_table.cpp
  params/preset.cpp
  params/param_docs.cpp
  camera/intrinsics.cpp
  io/depth_png.cpp
  io/recording.cpp
  io/background_recorder.cpp
  sources/source.cpp
  sources/frame_queue.cpp
  sources/prefetcher.cpp
  sources/recording_source.cpp
  sources/freenect_source.cpp
  sources/openni_source.cpp
  sources/source_factory.cpp
  sources/live_source.cpp
  segmentation/background_model.cpp
  segmentation/contours.cpp
  segmentation/no_background.cpp
  segmentation/segmenter.cpp
  segmentation/segmenter_grow.cpp
  segmentation/segmenter_without_background.cpp
  features/geodesic_map.cpp
  features/feature_detector.cpp
  features/protrusion_finder.cpp
  features/hungarian.cpp
  features/feature_tracker.cpp
  fitting/skeleton_model.cpp
  fitting/track_classifier.cpp
  fitting/hand_crossing.cpp
  fitting/nearest_body_points.cpp
  fitting/pose_problem.cpp
  fitting/skeleton_fitter.cpp
  eval/feature_scoring.cpp
  eval/joint_scoring.cpp
  pipeline/pipeline.cpp
  pipeline/pixel_explanation.cpp
  synthetic/body_model.cpp
  synthetic/motion_clip.cpp
  synthetic/depth_renderer.cpp
  synthetic/kinect_sensor_model.cpp
  synthetic/synthetic_source.cpp
  ${OPENSF_EMBEDDED_MOTIONS}
  session/tracking_session.cpp
  session/state_cache.cpp
  session/script.cpp
)
find_package(Threads REQUIRED)  # the tracking session's thread
target_include_directories(opensf_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(opensf_core
  PUBLIC opensf::opencv opensf::eigen opensf::json Threads::Threads
  PRIVATE opensf::openni2 opensf::freenect opensf::flann opensf_warnings)

# The core must never depend on the GUI stack.
get_target_property(_core_libs opensf_core LINK_LIBRARIES)
foreach(_lib IN LISTS _core_libs)
  if(_lib MATCHES "glfw|imgui|OpenGL|opensf::gl|opensf_gl")
    message(FATAL_ERROR "opensf_core must not link ${_lib}: the core stays headless")
  endif()
endforeach()
