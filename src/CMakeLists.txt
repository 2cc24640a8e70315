# The ROS-free core: one library built from the layer folders below, in the order of the layers
# (each includes only those before it; test/python/test_layers.py checks that). Plain CMake: the catkin
# package uses this target, and `cmake -DMRG_WITH_ROS=OFF` builds it with no ROS installed.
set(MRG_CORE_LAYERS util map graph topology guidance experiment fleet)
set(MRG_CORE_LAYERS ${MRG_CORE_LAYERS} PARENT_SCOPE)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
# Header-only parts in the core: Boost.Math (statistics), Boost.Graph (Dijkstra); the tools'
# command-line reader links Boost.Program_options.
find_package(Boost REQUIRED COMPONENTS program_options)

set(MRG_CORE_SOURCES)
foreach(layer ${MRG_CORE_LAYERS})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  list(APPEND MRG_CORE_SOURCES ${layer_sources})
endforeach()
add_library(multi_robot_guidance_core ${MRG_CORE_SOURCES})
target_include_directories(multi_robot_guidance_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> ${OpenCV_INCLUDE_DIRS})
target_link_libraries(multi_robot_guidance_core PUBLIC
  ${OpenCV_LIBS} yaml-cpp Threads::Threads Boost::boost)

# Code of the command-line tools only (their shared command-line reader and exit statuses); the
# tools themselves are src/tools/*.cpp with a main() each.
add_library(multi_robot_guidance_tools STATIC ${CMAKE_CURRENT_SOURCE_DIR}/tools/command_line.cpp)
target_include_directories(multi_robot_guidance_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
target_link_libraries(multi_robot_guidance_tools PUBLIC multi_robot_guidance_core
  Boost::program_options)
set_target_properties(multi_robot_guidance_tools PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB MRG_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
list(REMOVE_ITEM MRG_TOOL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tools/command_line.cpp)
set(MRG_TOOLS)
foreach(tool_source ${MRG_TOOL_SOURCES})
  get_filename_component(tool_name ${tool_source} NAME_WE)
  add_executable(${tool_name} ${tool_source})
  target_link_libraries(${tool_name} multi_robot_guidance_tools)
  list(APPEND MRG_TOOLS ${tool_name})
endforeach()
set(MRG_TOOLS ${MRG_TOOLS} PARENT_SCOPE)
