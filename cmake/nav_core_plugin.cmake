# The nav_core plugin energy_dwa_local_planner/EnergyDWAPlannerROS for move_base (DESIGN.md §2).
# Included from CMakeLists.txt after ros_nodes.cmake (it links edwa_ros, which has no simulator). nav_core and costmap_2d
# are looked for on their own, so the main find_package(catkin ...) stays as it is: a ROS Noetic
# install has them; Debian 12 packages neither, and then only the plugin is skipped.

find_package(nav_core QUIET)
find_package(costmap_2d QUIET)

if(nav_core_FOUND AND costmap_2d_FOUND)
  message(STATUS "energy_dwa_local_planner: building the nav_core plugin EnergyDWAPlannerROS "
                 "(nav_core ${nav_core_VERSION}, costmap_2d ${costmap_2d_VERSION})")
  # Exported by package.xml (<nav_core plugin=".../plugins/energy_dwa_local_planner.xml"/>),
  # which names lib/libenergy_dwa_planner_ros.
  add_library(energy_dwa_planner_ros
    src/ros/costmap_2d_view.cpp
    src/ros/energy_dwa_planner_ros.cpp
  )
  target_include_directories(energy_dwa_planner_ros SYSTEM PRIVATE ${nav_core_INCLUDE_DIRS} ${costmap_2d_INCLUDE_DIRS})
  target_link_libraries(energy_dwa_planner_ros edwa_ros edwa_planning ${nav_core_LIBRARIES} ${costmap_2d_LIBRARIES})
  add_dependencies(energy_dwa_planner_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

  # Real move_base on the simulator (launch/move_base_sim.launch), with the plugin and with the
  # real dwa_local_planner on the same launch. Needs move_base and dwa_local_planner at run time.
  if(CATKIN_ENABLE_TESTING)
    add_executable(test_move_base EXCLUDE_FROM_ALL test/ros/test_move_base.cpp)
    target_link_libraries(test_move_base edwa_ros_sim GTest::gtest)
    add_dependencies(tests test_move_base energy_dwa_planner_ros)
    foreach(t move_base_energy_obstacle move_base_energy_corridor move_base_energy_turtlebot_style move_base_dwa_obstacle)
      add_rostest(test/ros/${t}.test DEPENDENCIES test_move_base energy_dwa_planner_ros sim_node estimator_node)
    endforeach()
    # The plugin's cycle on a real Costmap2DROS, loaded through pluginlib: no allocation once warm.
    add_executable(test_plugin_cycle EXCLUDE_FROM_ALL test/ros/test_plugin_cycle.cpp)
    target_include_directories(test_plugin_cycle SYSTEM PRIVATE ${nav_core_INCLUDE_DIRS} ${costmap_2d_INCLUDE_DIRS})
    target_link_libraries(test_plugin_cycle ${costmap_2d_LIBRARIES} ${catkin_LIBRARIES} GTest::gtest)
    add_dependencies(tests test_plugin_cycle energy_dwa_planner_ros)
    add_rostest(test/ros/plugin_cycle.test DEPENDENCIES test_plugin_cycle energy_dwa_planner_ros)
    # Hostile messages on the plugin's and the simulator's inputs (test_hostile_messages: ros_nodes.cmake).
    add_rostest(test/ros/hostile_move_base.test DEPENDENCIES test_hostile_messages energy_dwa_planner_ros sim_node estimator_node)
    # rviz/energy_dwa.rviz and rviz/move_base_dwa.rviz name what these stacks advertise (no RViz needed).
    foreach(t rviz_move_base rviz_move_base_dwa)
      add_rostest(test/ros/${t}.test DEPENDENCIES energy_dwa_planner_ros sim_node estimator_node)
    endforeach()
  endif()
else()
  message(STATUS "energy_dwa_local_planner: skipping the nav_core plugin EnergyDWAPlannerROS: nav_core and/or "
                 "costmap_2d are not installed (e.g. on Debian 12, which packages neither); planner_node "
                 "provides the same planner without move_base; the move_base tests are skipped")
  # One test that says why the move_base tests do not run, so the summary shows it as skipped.
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(test_move_base_skipped test/ros/test_move_base_skipped.cpp)
    target_link_libraries(test_move_base_skipped GTest::gtest_main)
  endif()
endif()

# The plugin's ROS-side helpers (plan transform, odometry, load input, costmap cell copy, RViz
# messages) live in edwa_ros and are tested here, on every machine, without a ROS master.
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_plugin_helpers test/ros/test_plugin_helpers.cpp)
  target_link_libraries(test_plugin_helpers edwa_ros GTest::gtest_main)
  target_include_directories(test_plugin_helpers SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_definitions(test_plugin_helpers PRIVATE EDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
