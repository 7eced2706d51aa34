// Stamps of messages from outside. A stamp ahead of the clock would make every later message look
// out of order (or an old scan look fresh), and tf2 and ros::Duration throw std::runtime_error
// (not a tf2 exception) for times beyond 2^31 s: such a message is refused before anything
// computes with its stamp, and ages are taken in double seconds.
#pragma once

#include <ros/time.h>

namespace edwa::ros_conv {

// How far ahead of the receiver's clock a stamp may be (clocks of two nodes, a simulator's /clock).
constexpr double kMaxStampAheadS = 1.0;

inline bool aheadOfClock(const ros::Time& stamp, const ros::Time& now) {
  return stamp.toSec() > now.toSec() + kMaxStampAheadS;
}

}  // namespace edwa::ros_conv
