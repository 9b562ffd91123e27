# CI's own checks (tools/ci): the gcc -fsyntax-only pass of the release tree.
add_test(NAME gcc_syntax_check_fails_on_a_warning
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gcc_syntax_check_test.sh ${PROJECT_SOURCE_DIR}/tools/ci/gcc_syntax_check.py
                 ${CMAKE_CXX_COMPILER} ${CMAKE_CURRENT_BINARY_DIR}/syntax-check)
set_tests_properties(gcc_syntax_check_fails_on_a_warning PROPERTIES LABELS unit)
