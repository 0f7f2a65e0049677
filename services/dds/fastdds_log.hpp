// Fast DDS's own log (eprosima::fastdds::dds::Log) into the service's log: its errors as
// errors, and with --log-level debug or trace its warnings as well (Fast DDS prints errors
// only by default, straight to the terminal; the shared-memory transport's port failures, for
// one, are warnings). Held for the life of the service; on destruction Fast DDS's queue is
// flushed and its stock terminal printer put back, so nothing logs into a logger that is gone.
#pragma once

#include <spdlog/common.h>

namespace egomi::dds {

class FastDdsLogRoute {
 public:
  explicit FastDdsLogRoute(spdlog::level::level_enum level);
  ~FastDdsLogRoute();
  FastDdsLogRoute(const FastDdsLogRoute&) = delete;
  FastDdsLogRoute& operator=(const FastDdsLogRoute&) = delete;
};

}  // namespace egomi::dds
