# What knowing the load is worth (issue 12, item 3): symmetric and graded cases built from the
# shipped worlds (mission/load_worth.hpp), run with E-nominal, E and E-oracle and against the
# energy floor with the true load (load_worth tool; scripts/load_worth_report.py). Core code: no ROS.
add_library(edwa_load_worth src/mission/load_worth.cpp)
target_include_directories(edwa_load_worth PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(edwa_load_worth SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(edwa_load_worth PUBLIC edwa_sim edwa_core PRIVATE opencv_core opencv_imgcodecs)
set_target_properties(edwa_load_worth PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(load_worth src/tools/load_worth.cpp)
target_link_libraries(load_worth edwa_load_worth edwa_floor edwa_mission)
target_compile_definitions(load_worth PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

edwa_core_gtest(test_load_worth test/mission/test_load_worth.cpp)
if(CATKIN_ENABLE_TESTING)
  target_link_libraries(test_load_worth edwa_load_worth edwa_floor edwa_mission)
endif()
