// FastDdsLogRoute: see fastdds_log.hpp.
#include "services/dds/fastdds_log.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <spdlog/spdlog.h>

#include <memory>

namespace egomi::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

class SpdlogConsumer final : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    const auto level = entry.kind == fdds::Log::Kind::Error     ? spdlog::level::err
                       : entry.kind == fdds::Log::Kind::Warning ? spdlog::level::warn
                                                                : spdlog::level::debug;
    spdlog::log(level, "Fast DDS [{}] {} ({})", entry.context.category != nullptr ? entry.context.category : "",
                entry.message, entry.context.function != nullptr ? entry.context.function : "");
  }
};

}  // namespace

FastDdsLogRoute::FastDdsLogRoute(spdlog::level::level_enum level) {
  fdds::Log::ClearConsumers();
  fdds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
  fdds::Log::SetVerbosity(level <= spdlog::level::debug ? fdds::Log::Kind::Warning : fdds::Log::Kind::Error);
}

FastDdsLogRoute::~FastDdsLogRoute() {
  fdds::Log::Flush();
  fdds::Log::ClearConsumers();
  fdds::Log::RegisterConsumer(std::make_unique<fdds::StdoutErrConsumer>());
  fdds::Log::SetVerbosity(fdds::Log::Kind::Error);
}

}  // namespace egomi::dds
