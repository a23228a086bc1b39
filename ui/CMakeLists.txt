# opensf_ui: the workbench's panels and GL helpers, over opensf_core. The
# shaders are read at run time from shaders/ (installed beside the binary).
add_library(opensf_ui STATIC
  app_window.cpp
  layout.cpp
  workbench.cpp
  gl/shader_program.cpp
  gl/gl_objects.cpp
  gl/screenshot.cpp
  panels/depth_panel.cpp
  panels/image_view.cpp
  panels/skeleton_overlay.cpp
  panels/segmentation_panel.cpp
  panels/geodesic_panel.cpp
  panels/features_panel.cpp
  panels/track_verdict_text.cpp
  panels/ground_truth_panel.cpp
  panels/view3d_panel.cpp
  panels/parameters_panel.cpp
  panels/playback_bar.cpp
  panels/source_panel.cpp
  panels/timing_panel.cpp
  panels/help_window.cpp
  panels/recorder_panel.cpp
)
target_include_directories(opensf_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(opensf_ui
  PUBLIC opensf_core opensf::imgui opensf::gl opensf::glm
  PRIVATE opensf_warnings)
