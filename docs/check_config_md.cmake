# ctest docs_config_md: docs/config.md must be exactly what `trailswarm config --markdown` prints,
# so the parameter reference cannot drift from the table in core/config.cpp. Arguments: CLI, DOC.
execute_process(COMMAND ${CLI} config --markdown OUTPUT_VARIABLE generated RESULT_VARIABLE code)
file(READ ${DOC} committed)
if(NOT code EQUAL 0 OR NOT generated STREQUAL committed)
  message(FATAL_ERROR "${DOC} is out of date; regenerate it:\n"
    "  build/trailswarm config --markdown > docs/config.md")
endif()
