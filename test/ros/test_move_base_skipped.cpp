// Built instead of the move_base rostests where ROS navigation is not available (no Noetic
// navigation installed and no snapshot in ../shared/upstream/): says so once, as a skipped test.
#include <gtest/gtest.h>

TEST(MoveBase, SkippedWithoutRosNavigation) {
  GTEST_SKIP() << "move_base tests skipped: no ROS navigation (nav_core, costmap_2d, move_base) on this machine; "
                  "install ROS Noetic's navigation or put the upstream snapshot in ../shared/upstream/ "
                  "(scripts/build_navigation.sh) to run them";
}
