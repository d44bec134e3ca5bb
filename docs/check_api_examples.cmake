# ctest docs_api_examples: the C++ programs in docs/api.md are the examples the install_consumer
# test builds and runs, from their first #include on, so the documented code compiles. Arguments:
# DOC, EXAMPLES (the example files).
file(READ ${DOC} doc)
foreach(example IN LISTS EXAMPLES)
  file(READ ${example} code)
  string(FIND "${code}" "#include" start)
  string(SUBSTRING "${code}" ${start} -1 code)
  string(FIND "${doc}" "```cpp\n${code}```\n" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${DOC} does not show ${example} as it is (from its first #include)")
  endif()
endforeach()
