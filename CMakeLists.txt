cmake_minimum_required(VERSION 3.16)
project(multi_robot_guidance)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

# MRG_WITH_ROS=OFF builds only the ROS-free core, its command-line tools, gtests and benchmarks
# with plain CMake (no catkin): `cmake -S . -B build-core -DMRG_WITH_ROS=OFF`.
option(MRG_WITH_ROS "Build the catkin package (ROS nodes, messages, rostests)" ON)
option(MRG_BUILD_TESTS "Build the core's gtests (catkin: with CATKIN_ENABLE_TESTING)" ON)

if(NOT MRG_WITH_ROS)
  enable_testing()
  add_subdirectory(src)
  set(MRG_EXECUTABLES ${MRG_TOOLS})
  include(cmake/core_tests.cmake)
  option(MRG_FUZZ "Build the libFuzzer targets of the readers (clang; scripts/fuzz.sh)" OFF)
  if(MRG_FUZZ)
    include(cmake/fuzz.cmake)
  endif()
  return()
endif()

find_package(catkin REQUIRED COMPONENTS
  roscpp std_msgs std_srvs geometry_msgs nav_msgs visualization_msgs
  tf2 tf2_ros tf2_geometry_msgs message_generation)

# ---- Python package multi_robot_guidance (src/multi_robot_guidance/, setup.py): on the devel
# space's PYTHONPATH, merged with the generated messages (multi_robot_guidance.msg, .srv).
# Before generate_messages(), as catkin requires.
catkin_python_setup()

# ---- ROS interfaces -------------------------------------------------------------------------
file(GLOB MRG_MSG_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg CONFIGURE_DEPENDS msg/*.msg)
file(GLOB MRG_SRV_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/srv CONFIGURE_DEPENDS srv/*.srv)
if(MRG_MSG_FILES)
  add_message_files(FILES ${MRG_MSG_FILES})
endif()
if(MRG_SRV_FILES)
  add_service_files(FILES ${MRG_SRV_FILES})
endif()
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
# On a fresh build folder catkin caches PYTHONPATH before genpy has created the devel python
# folder; regenerating the cache lets Python tests import the generated messages.
safe_execute_process(COMMAND ${GENERATE_ENVIRONMENT_CACHE_COMMAND})

# The core's public headers name OpenCV types (the stage pictures), so packages that use the
# core get OpenCV's include path through catkin; src/CMakeLists.txt finds the rest.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS message_runtime roscpp std_msgs std_srvs geometry_msgs nav_msgs
                 visualization_msgs tf2 tf2_ros tf2_geometry_msgs
  DEPENDS OpenCV)

# ---- Core library and command-line tools (src/CMakeLists.txt): the algorithms, no ROS --------
add_subdirectory(src)
set(MRG_EXECUTABLES ${MRG_TOOLS})
# Benchmarks and the core's gtests: the same file as the plain-CMake build.
include(cmake/core_tests.cmake)

# ---- ROS nodes: nodes/lib holds message <-> core conversions, nodes/*.cpp one node each ------
file(GLOB MRG_ROS_LIB_SOURCES CONFIGURE_DEPENDS nodes/lib/*.cpp)
set(MRG_ROS_LIBRARIES)
if(MRG_ROS_LIB_SOURCES)
  add_library(${PROJECT_NAME}_ros ${MRG_ROS_LIB_SOURCES})
  target_include_directories(${PROJECT_NAME}_ros PUBLIC nodes ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_generate_messages_cpp)
  set(MRG_ROS_LIBRARIES ${PROJECT_NAME}_ros)
endif()
file(GLOB MRG_NODE_SOURCES CONFIGURE_DEPENDS nodes/*.cpp)
foreach(node_source ${MRG_NODE_SOURCES})
  get_filename_component(node_name ${node_source} NAME_WE)
  add_executable(${node_name} ${node_source})
  target_include_directories(${node_name} PRIVATE nodes ${catkin_INCLUDE_DIRS})
  target_link_libraries(${node_name} ${MRG_ROS_LIBRARIES} ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  add_dependencies(${node_name} ${PROJECT_NAME}_generate_messages_cpp)
  list(APPEND MRG_EXECUTABLES ${node_name})
endforeach()

if(MRG_EXECUTABLES)
  set_target_properties(${MRG_EXECUTABLES} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# ---- Install --------------------------------------------------------------------------------
install(TARGETS ${PROJECT_NAME}_core ${MRG_ROS_LIBRARIES} ${MRG_EXECUTABLES}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config rviz maps studies DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# Python programs: the entry points of scripts/ and the Python nodes of nodes/ (no extension:
# rosrun NAME). The modules they import are the package, installed by catkin_python_setup().
file(GLOB MRG_PYTHON_PROGRAMS CONFIGURE_DEPENDS scripts/*.py)
list(APPEND MRG_PYTHON_PROGRAMS nodes/simulated_human nodes/study_server nodes/rviz_view)
catkin_install_python(PROGRAMS ${MRG_PYTHON_PROGRAMS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- Tests: gtest for the core (test/test_*.cpp), rostest for the nodes (test/rostest/*.test)
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB MRG_ROSTESTS CONFIGURE_DEPENDS test/rostest/*.test)
  foreach(rostest_file ${MRG_ROSTESTS})
    add_rostest(${rostest_file})
  endforeach()
  # gtests of nodes/lib (message and marker conversions) that link the ROS library but need no
  # master (test/ros/test_*.cpp), run by ctest like the core's.
  file(GLOB MRG_ROS_GTEST_SOURCES CONFIGURE_DEPENDS test/ros/test_*.cpp)
  foreach(test_source ${MRG_ROS_GTEST_SOURCES})
    get_filename_component(test_name ${test_source} NAME_WE)
    add_executable(${test_name} EXCLUDE_FROM_ALL ${test_source})
    target_include_directories(${test_name} PRIVATE nodes ${catkin_INCLUDE_DIRS})
    target_link_libraries(${test_name} ${MRG_ROS_LIBRARIES} ${PROJECT_NAME}_core
      ${catkin_LIBRARIES} GTest::gtest_main)
    add_dependencies(${test_name} ${PROJECT_NAME}_generate_messages_cpp)
    add_dependencies(tests ${test_name})
    set_target_properties(${test_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${MRG_TEST_BIN_DIR})
    add_test(NAME ${test_name} COMMAND ${test_name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()
  # The test nodes of the .test files go to devel/share/<package>/test_nodes: roslaunch finds a
  # node type under the package's share folder too, but rosrun's completion offers only
  # devel/lib/<package> and the source folder's executables (the Python check nodes there are
  # not executable; each gets a wrapper here that runs it).
  set(MRG_TEST_NODE_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/test_nodes)
  file(GLOB MRG_PYTHON_TEST_NODES CONFIGURE_DEPENDS test/rostest/*_check.py)
  foreach(py_node ${MRG_PYTHON_TEST_NODES})
    get_filename_component(py_node_name ${py_node} NAME)
    get_filename_component(py_node_real ${py_node} REALPATH)
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_nodes/${py_node_name}
      "#!/bin/sh\n# Generated by CMakeLists.txt: runs the rostest check node test/rostest/${py_node_name}.\n"
      "exec /usr/bin/python3 '${py_node_real}' \"$@\"\n")
    file(COPY ${CMAKE_CURRENT_BINARY_DIR}/test_nodes/${py_node_name} DESTINATION ${MRG_TEST_NODE_DIR}
      FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  endforeach()
  # C++ test nodes used by the .test files (test/rostest/*.cpp); built by the `tests` target.
  file(GLOB MRG_ROSTEST_NODES CONFIGURE_DEPENDS test/rostest/*.cpp)
  foreach(node_source ${MRG_ROSTEST_NODES})
    get_filename_component(node_name ${node_source} NAME_WE)
    add_executable(${node_name} EXCLUDE_FROM_ALL ${node_source})
    target_include_directories(${node_name} PRIVATE nodes ${catkin_INCLUDE_DIRS} ${GTEST_INCLUDE_DIRS})
    target_link_libraries(${node_name} ${MRG_ROS_LIBRARIES} ${PROJECT_NAME}_core
      ${catkin_LIBRARIES} GTest::gtest)
    add_dependencies(${node_name} ${PROJECT_NAME}_generate_messages_cpp)
    add_dependencies(tests ${node_name})
    set_target_properties(${node_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${MRG_TEST_NODE_DIR})
    # Where the package's programs are (the check nodes run build_graph and map_publisher).
    target_compile_definitions(${node_name} PRIVATE
      MRG_PROGRAM_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  endforeach()
endif()

# ---- Python tests (test/python/test_*.py, unittest) run by ctest with the devel environment --
if(CATKIN_ENABLE_TESTING)
  file(GLOB MRG_PYTHON_TESTS CONFIGURE_DEPENDS test/python/test_*.py)
  foreach(py_test ${MRG_PYTHON_TESTS})
    get_filename_component(py_test_name ${py_test} NAME_WE)
    # The real path, so a test that looks beside the checkout (../shared) finds it.
    get_filename_component(py_test_real ${py_test} REALPATH)
    add_test(NAME python_${py_test_name}
      COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /usr/bin/python3 ${py_test_real}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endforeach()
endif()
