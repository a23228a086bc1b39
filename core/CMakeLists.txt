# opensf_core: the tracking library. No OpenGL, GLFW or ImGui: it runs
# headless in the CLI, the tests and the benchmark.
add_library(opensf_core STATIC
  util/file_util.cpp
  params/param_table.cpp
  params/preset.cpp
  params/param_docs.cpp
  camera/intrinsics.cpp
  io/depth_png.cpp
  io/recording.cpp
  sources/recording_source.cpp
  sources/source_factory.cpp
  pipeline/pipeline.cpp
  session/tracking_session.cpp
  session/script.cpp
)
find_package(Threads REQUIRED)  # the tracking session's thread
target_include_directories(opensf_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(opensf_core
  PUBLIC opensf::opencv opensf::eigen opensf::json Threads::Threads
  PRIVATE opensf_warnings)

# The core must never depend on the GUI stack.
get_target_property(_core_libs opensf_core LINK_LIBRARIES)
foreach(_lib IN LISTS _core_libs)
  if(_lib MATCHES "glfw|imgui|OpenGL|opensf::gl|opensf_gl")
    message(FATAL_ERROR "opensf_core must not link ${_lib}: the core stays headless")
  endif()
endforeach()
