// lifecycle_name: see lifecycle_name.hpp.
#include "services/dds/lifecycle_name.hpp"

namespace egomi::dds {

const char* lifecycle_name(msg::LifecycleState state) {
  switch (state) {
    case msg::LIFECYCLE_UNCONFIGURED: return "UNCONFIGURED";
    case msg::LIFECYCLE_CONFIGURED: return "CONFIGURED";
    case msg::LIFECYCLE_INACTIVE: return "INACTIVE";
    case msg::LIFECYCLE_ACTIVE: return "ACTIVE";
    case msg::LIFECYCLE_ERROR: return "ERROR";
    case msg::LIFECYCLE_FINALIZED: return "FINALIZED";
  }
  return "?";
}

}  // namespace egomi::dds
