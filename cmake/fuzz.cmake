# libFuzzer targets of the readers (test/fuzz/fuzz_*.cpp, one target each), built by
# scripts/fuzz.sh (`make fuzz`) in build-fuzz/ with clang: `cmake -DMRG_WITH_ROS=OFF -DMRG_FUZZ=ON`
# and CMAKE_CXX_FLAGS carrying -fsanitize=fuzzer-no-link,address,undefined for the whole core.
# Expects the target multi_robot_guidance_core. docs/fuzzing.md describes the targets.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MRG_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++")
endif()
add_custom_target(fuzz_targets)
file(GLOB MRG_FUZZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/fuzz/fuzz_*.cpp)
foreach(fuzz_source ${MRG_FUZZ_SOURCES})
  get_filename_component(fuzz_name ${fuzz_source} NAME_WE)
  add_executable(${fuzz_name} EXCLUDE_FROM_ALL ${fuzz_source})
  target_link_libraries(${fuzz_name} multi_robot_guidance_core)
  target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets ${fuzz_name})
endforeach()
