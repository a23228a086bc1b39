add_executable(opensf
  cli/main.cpp
  cli/cli_common.cpp
  cli/params_command.cpp
  cli/info_command.cpp
  cli/convert_command.cpp
  cli/track_command.cpp
  cli/record_command.cpp
  cli/features_command.cpp
  cli/segment_command.cpp
)
target_include_directories(opensf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(opensf PRIVATE opensf_core opensf::cli11 opensf_warnings)
