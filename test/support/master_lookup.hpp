// Where a running ROS node serves XML-RPC, asked of the master (as rosnode does), for tests that
// call a node's slave API (getPid, shutdown).
#pragma once

#include <string>

#include <ros/master.h>
#include <ros/this_node.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace edwa::test {

// False when the master does not know `node`.
inline bool lookupNode(const std::string& node, std::string& host, int& port) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, true)) return false;
  const std::string uri = payload;  // http://host:port/
  const auto host_at = uri.find("://") + 3, port_at = uri.find(':', host_at);
  host = uri.substr(host_at, port_at - host_at);
  port = std::stoi(uri.substr(port_at + 1));
  return true;
}

}  // namespace edwa::test
