# tools/common: the JSON reader every tool uses.
stickslip_add_gtest(tools_common_test
  SOURCES json_reader_test.cpp
  LIBS stickslip_tool_common)
