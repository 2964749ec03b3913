// SPDX-License-Identifier: MIT
// ros/console.h's log macros (tools/bench-original/ros/ros.h).
#include <ros/ros.h>
