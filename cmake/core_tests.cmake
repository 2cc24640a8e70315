# Benchmarks (make bench) and the core's gtests, shared by the catkin build and the plain-CMake
# core build (MRG_WITH_ROS=OFF). Expects the target multi_robot_guidance_core and MRG_EXECUTABLES.
# Neither goes where rosrun looks (catkin's devel/lib/<package>, whose programs `rosrun
# multi_robot_guidance <TAB>` offers): benchmarks go to <build>/bench (scripts/bench.sh runs
# them from there), gtests to <build>/test_bin (ctest knows their paths).
set(MRG_BENCH_DIR ${CMAKE_BINARY_DIR}/bench)
set(MRG_TEST_BIN_DIR ${CMAKE_BINARY_DIR}/test_bin)

# ---- Benchmarks: timing programs, never run as tests; they time with Google Benchmark ----------
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB MRG_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/benchmarks/*.cpp)
  foreach(bench_source ${MRG_BENCH_SOURCES})
    get_filename_component(bench_name ${bench_source} NAME_WE)
    add_executable(${bench_name} ${bench_source})
    target_link_libraries(${bench_name} multi_robot_guidance_core benchmark::benchmark)
    set_target_properties(${bench_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${MRG_BENCH_DIR})
  endforeach()
else()
  message(STATUS "Google Benchmark (libbenchmark-dev) not found: the benchmark programs are not built")
endif()

# ---- gtests of the core (test/test_*.cpp): built by the `tests` target, run by ctest ---------
if(MRG_WITH_ROS)
  set(MRG_TESTS_ENABLED ${CATKIN_ENABLE_TESTING})
else()
  set(MRG_TESTS_ENABLED ${MRG_BUILD_TESTS})
endif()
if(MRG_TESTS_ENABLED)
  find_package(GTest REQUIRED)
  if(NOT TARGET tests)
    add_custom_target(tests)
  endif()
  # The source folder may be reached through a link (see the Makefile); tests that look beside
  # the checkout (../shared) use the real path.
  get_filename_component(MRG_REAL_PACKAGE_XML ${PROJECT_SOURCE_DIR}/package.xml REALPATH)
  get_filename_component(MRG_REAL_SOURCE_DIR ${MRG_REAL_PACKAGE_XML} DIRECTORY)
  file(GLOB MRG_GTEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/test_*.cpp)
  foreach(test_source ${MRG_GTEST_SOURCES})
    get_filename_component(test_name ${test_source} NAME_WE)
    add_executable(${test_name} EXCLUDE_FROM_ALL ${test_source})
    target_link_libraries(${test_name} multi_robot_guidance_tools GTest::gtest_main)
    target_compile_definitions(${test_name} PRIVATE MRG_SOURCE_DIR="${MRG_REAL_SOURCE_DIR}")
    set_target_properties(${test_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${MRG_TEST_BIN_DIR})
    add_dependencies(tests ${test_name})
    add_test(NAME ${test_name} COMMAND ${test_name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
endif()

# ---- A short fuzzing run (scripts/fuzz.sh, 10 s per target, two at a time) -------------------
# In the plain-CMake build only, so that `make test` runs it once. The fuzz targets are built
# with clang in build-fuzz/ (incrementally: the first run builds the core with the sanitizers);
# skipped, saying why, when clang or libFuzzer is missing.
if(MRG_TESTS_ENABLED AND NOT MRG_WITH_ROS AND NOT MRG_FUZZ)
  add_test(NAME fuzz_short COMMAND ${MRG_REAL_SOURCE_DIR}/scripts/fuzz.sh 10
           WORKING_DIRECTORY ${MRG_REAL_SOURCE_DIR})
  set_tests_properties(fuzz_short PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 3600
                       ENVIRONMENT "FUZZ_PARALLEL=2;JOBS=2")
endif()
