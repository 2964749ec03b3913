// SPDX-License-Identifier: MIT
// Stands in for ROS 1's ros/ros.h when the authors' PrediKCS search or PrediKCT tree is built
// alone (tools/bench-original): log macros that print nothing (and a logger level nobody
// reads), the empty ros::NodeHandle that Debian's urdf/model.h names, and ros::param over a
// map in this process.
#ifndef PKS_BENCH_ORIGINAL_ROS_H
#define PKS_BENCH_ORIGINAL_ROS_H

#include <stdlib.h>  // as ros/platform.h: their abs(double) calls take the double overload

#include <boost/shared_ptr.hpp>  // roscpp's headers bring these; PrediKCT's rely on it
#include <boost/weak_ptr.hpp>

#include <map>
#include <string>
#include <vector>

#define ROS_DEBUG(...) do {} while (0)
#define ROS_INFO(...) do {} while (0)
#define ROS_WARN(...) do {} while (0)
#define ROS_ERROR(...) do {} while (0)
#define ROS_FATAL(...) do {} while (0)

#define ROSCONSOLE_DEFAULT_NAME "ros"

namespace ros {
class NodeHandle {};

namespace console {
namespace levels {
enum Level { Debug, Info, Warn, Error, Fatal };
}
inline void set_logger_level(const char*, levels::Level) {}
}  // namespace console

namespace param {
namespace store {
template <class T>
std::map<std::string, T>& of() {
  static std::map<std::string, T> m;
  return m;
}
template <class T>
bool find(const std::string& key, T* out) {
  const auto it = of<T>().find(key);
  if (it == of<T>().end()) return false;
  *out = it->second;
  return true;
}
}  // namespace store

inline bool get(const std::string& key, std::string& out) { return store::find(key, &out); }
inline bool get(const std::string& key, int& out) { return store::find(key, &out); }
inline bool get(const std::string& key, std::vector<double>& out) { return store::find(key, &out); }
inline bool get(const std::string& key, double& out) {  // an int parameter reads as a double too
  int i = 0;
  if (store::find(key, &out)) return true;
  if (!store::find(key, &i)) return false;
  out = i;
  return true;
}
template <class T>
void set(const std::string& key, const T& v) {
  store::of<T>()[key] = v;
}
inline void set(const std::string& key, const char* v) { store::of<std::string>()[key] = v; }
}  // namespace param
}  // namespace ros

#endif
