add_executable(granudiff_tests
  test_main.cpp
)
target_link_libraries(granudiff_tests PRIVATE granudiff_core Catch2::Catch2 GSL::gsl)
include(Catch)
catch_discover_tests(granudiff_tests)
