add_executable(opensf
  cli/main.cpp
  cli/cli_common.cpp
  cli/param_options.cpp
  cli/params_command.cpp
  cli/info_command.cpp
  cli/convert_command.cpp
  cli/track_command.cpp
  cli/record_command.cpp
  cli/features_command.cpp
  cli/segment_command.cpp
  cli/eval_command.cpp
  cli/bench_command.cpp
  cli/allocation_counter.cpp
  cli/stage_allocations.cpp
)
target_include_directories(opensf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(opensf PRIVATE opensf_core opensf::cli11 opensf_warnings)

# The workbench (GUI). Shaders are read at run time: shaders/ beside the
# installed binary, else the source tree's, else --shaders DIR.
add_executable(opensf-workbench workbench/main.cpp)
target_link_libraries(opensf-workbench PRIVATE opensf_ui opensf::cli11 opensf_warnings)
target_compile_definitions(opensf-workbench PRIVATE OPENSF_SHADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}/shaders")
include(GNUInstallDirs)
install(TARGETS opensf opensf-workbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/ DESTINATION ${CMAKE_INSTALL_BINDIR}/shaders)
