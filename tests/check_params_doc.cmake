# Fails when docs/parameters.md is not what `opensf params --format md` prints.
execute_process(COMMAND ${OPENSF} params --format md OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "opensf params --format md failed (${rc})")
endif()
file(READ ${DOC} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "docs/parameters.md is stale: run ./dev docs and commit the result")
endif()
