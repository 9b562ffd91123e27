# tools/common/mesh*: STL input and exact geometry queries; tools/common/rotation.
stickslip_add_gtest(tools_mesh_test SOURCES mesh_test.cpp rotation_test.cpp LIBS stickslip_tool_common)
