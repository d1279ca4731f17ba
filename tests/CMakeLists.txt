add_executable(revsph_tests test_main.cpp)
target_link_libraries(revsph_tests PRIVATE revsph_core doctest::doctest)
add_test(NAME unit COMMAND revsph_tests)
