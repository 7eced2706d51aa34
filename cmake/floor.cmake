# The energy floor (issue 12, item 2): the least energy and the least time a route allows, from the
# core's models (floor/energy_floor.hpp). Core code: no ROS.
add_library(edwa_floor
  src/floor/energy_floor.cpp
  src/floor/floor_drive.cpp
  src/floor/floor_map.cpp
  src/floor/floor_path.cpp
  src/floor/floor_trajectory.cpp
  src/floor/lattice_search.cpp
  src/floor/speed_profile.cpp
  src/floor/tracking_controller.cpp
)
target_include_directories(edwa_floor PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(edwa_floor PUBLIC edwa_planning edwa_sim edwa_core)
set_target_properties(edwa_floor PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(energy_floor src/tools/energy_floor.cpp)
target_link_libraries(energy_floor edwa_floor edwa_mission)
target_compile_definitions(energy_floor PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

edwa_core_gtest(test_energy_floor test/floor/test_energy_floor.cpp)
if(CATKIN_ENABLE_TESTING)
  target_link_libraries(test_energy_floor edwa_floor edwa_mission)
endif()

edwa_core_gtest(test_floor_drive test/floor/test_floor_drive.cpp)
if(CATKIN_ENABLE_TESTING)
  target_link_libraries(test_floor_drive edwa_floor)
endif()
