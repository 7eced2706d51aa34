# The thin ROS layer: nodes translating messages to core types and back (DESIGN.md §2).
# edwa_ros: what the planner's hosts need (the nav_core plugin, planner_node) and estimator_node:
# conversions, parameters, costmap and plan handling, debug markers; no simulator, so move_base
# loading the plugin loads neither ODE nor OctoMap. edwa_ros_sim: the simulator's and the mission's
# nodes on top of it.
add_library(edwa_ros
  src/ros/conversions.cpp
  src/ros/cost_grid.cpp
  src/ros/estimator_node.cpp
  src/ros/load_estimate_input.cpp
  src/ros/odometry_velocity.cpp
  src/ros/plan_transform.cpp
  src/ros/planner_debug.cpp
  src/ros/planner_host.cpp
  src/ros/planner_node.cpp
  src/ros/planner_params_ros.cpp
)
target_include_directories(edwa_ros PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(edwa_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(edwa_ros PUBLIC edwa_estimation edwa_planning edwa_map ${catkin_LIBRARIES})
add_dependencies(edwa_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

add_library(edwa_ros_sim
  src/ros/mission_node.cpp
  src/ros/sim_node.cpp
)
target_link_libraries(edwa_ros_sim PUBLIC edwa_ros edwa_sim edwa_mission)

add_executable(sim_node src/nodes/sim_node_main.cpp)
target_link_libraries(sim_node edwa_ros_sim)
add_executable(estimator_node src/nodes/estimator_node_main.cpp)
target_link_libraries(estimator_node edwa_ros)
add_executable(planner_node src/nodes/planner_node_main.cpp)
target_link_libraries(planner_node edwa_ros)
add_executable(mission_node src/nodes/mission_node_main.cpp)
target_link_libraries(mission_node edwa_ros_sim)

if(CATKIN_ENABLE_TESTING)
  # dwa_local_planner configurations on the planner (its defaults from its sources when they are
  # here, a turtlebot-style file, older names), and one default per parameter everywhere; no master.
  catkin_add_gtest(test_dwa_params test/ros/test_dwa_params.cpp)
  target_link_libraries(test_dwa_params edwa_ros edwa_mission GTest::gtest_main)  # (drives the obstacle world)
  target_compile_definitions(test_dwa_params PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catkin_add_gtest(test_parameter_defaults test/ros/test_parameter_defaults.cpp)
  target_link_libraries(test_parameter_defaults edwa_ros GTest::gtest_main)
  target_compile_definitions(test_parameter_defaults PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_sim_node test/ros/sim_node.test test/ros/test_sim_node.cpp)
  target_link_libraries(test_sim_node edwa_ros_sim GTest::gtest)
  target_include_directories(test_sim_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  add_rostest_gtest(test_estimator_node test/ros/estimator.test test/ros/test_estimator_node.cpp)
  target_link_libraries(test_estimator_node ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(test_estimator_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_estimator_node ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest(test/ros/estimator_mlp_window.test DEPENDENCIES test_estimator_node sim_node estimator_node)
  add_rostest_gtest(test_estimator_replay test/ros/estimator_replay.test test/ros/test_estimator_replay.cpp)
  target_link_libraries(test_estimator_replay ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(test_estimator_replay SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(test_estimator_replay ${PROJECT_NAME}_generate_messages_cpp estimator_node)
  add_executable(test_navigation EXCLUDE_FROM_ALL test/ros/test_navigation.cpp)
  target_link_libraries(test_navigation edwa_ros_sim GTest::gtest)
  add_dependencies(tests test_navigation)
  add_rostest(test/ros/navigation_corridor.test DEPENDENCIES test_navigation)
  add_rostest(test/ros/navigation_obstacle.test DEPENDENCIES test_navigation)
  add_executable(test_safety EXCLUDE_FROM_ALL test/ros/test_safety.cpp)
  target_link_libraries(test_safety edwa_ros_sim GTest::gtest)
  add_dependencies(tests test_safety)
  add_rostest(test/ros/navigation_safety.test DEPENDENCIES test_safety)
  add_rostest(test/ros/navigation_dead_sim.test DEPENDENCIES test_safety)
  add_rostest(test/ros/navigation_progress.test DEPENDENCIES test_safety)
  # Hostile messages and service calls on every input of the running nodes (issue 16, Deliver 4).
  add_executable(test_hostile_messages EXCLUDE_FROM_ALL test/ros/test_hostile_messages.cpp)
  target_link_libraries(test_hostile_messages edwa_ros_sim GTest::gtest)
  add_dependencies(tests test_hostile_messages)
  add_rostest(test/ros/hostile_navigation.test DEPENDENCIES test_hostile_messages sim_node estimator_node planner_node)
  add_executable(test_demo_section EXCLUDE_FROM_ALL test/ros/test_demo_section.cpp)
  target_link_libraries(test_demo_section edwa_ros_sim GTest::gtest)
  add_dependencies(tests test_demo_section)
  add_rostest(test/ros/demo_section_a.test DEPENDENCIES test_demo_section mission_node)
  # rviz/*.rviz and the launch files' rviz:=true (test/ros/rviz_config_topics.py; no RViz needed).
  add_rostest(test/ros/rviz_planner_node.test DEPENDENCIES sim_node estimator_node planner_node)
endif()
