# One executable per test_*.cpp, each registered with ctest.
find_package(GTest REQUIRED)
file(GLOB MF_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${MF_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE meshfilters_core GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
endforeach()

# Benchmarks (not tests): run by hand, see docs/benchmarks*.md.
add_executable(bench_denoise bench_denoise.cpp)
target_link_libraries(bench_denoise PRIVATE meshfilters_core)
add_executable(bench_cut_pursuit bench_cut_pursuit.cpp)
target_link_libraries(bench_cut_pursuit PRIVATE meshfilters_core)
add_executable(bench_max_flow bench_max_flow.cpp)
target_link_libraries(bench_max_flow PRIVATE meshfilters_core)
