# tools/common: the JSON reader and the file reading and atomic writing every tool uses.
stickslip_add_gtest(tools_common_test
  SOURCES json_reader_test.cpp atomic_file_test.cpp
  LIBS stickslip_tool_common)
