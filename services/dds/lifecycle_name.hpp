// The printable name of a LifecycleState ("ACTIVE", "ERROR", ...), for tools that show health.
#pragma once

#include "egomi_msgs/Common.h"

namespace egomi::dds {

const char* lifecycle_name(msg::LifecycleState state);

}  // namespace egomi::dds
