// Implementation of the stderr logger with optional journald priority prefixes.
#include "services/core/log.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/base_sink.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

namespace egomi {
namespace {

// Writes formatted lines to stderr, prefixed with "<priority>" when journald reads them.
class StderrSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit StderrSink(bool journal) : journal_(journal) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    spdlog::memory_buf_t formatted;
    formatter_->format(msg, formatted);
    if (journal_) std::fprintf(stderr, "<%d>", syslog_priority(msg.level));
    std::fwrite(formatted.data(), 1, formatted.size(), stderr);
  }
  void flush_() override { std::fflush(stderr); }

 private:
  static int syslog_priority(spdlog::level::level_enum level) {
    switch (level) {
      case spdlog::level::trace:
      case spdlog::level::debug: return 7;
      case spdlog::level::info: return 6;
      case spdlog::level::warn: return 4;
      case spdlog::level::err: return 3;
      case spdlog::level::critical: return 2;
      default: return 6;
    }
  }
  bool journal_;
};

}  // namespace

spdlog::level::level_enum parse_log_level(std::string_view text) {
  static constexpr std::pair<std::string_view, spdlog::level::level_enum> kLevels[] = {
      {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug},
      {"info", spdlog::level::info},   {"warn", spdlog::level::warn},
      {"error", spdlog::level::err},   {"critical", spdlog::level::critical},
      {"off", spdlog::level::off}};
  for (const auto& [name, level] : kLevels) {
    if (name == text) return level;
  }
  throw std::invalid_argument("unknown log level '" + std::string(text) +
                              "' (expected trace, debug, info, warn, error, critical or off)");
}

void init_logging(const std::string& service, spdlog::level::level_enum level) {
  const bool journal = std::getenv("JOURNAL_STREAM") != nullptr;
  auto sink = std::make_shared<StderrSink>(journal);
  auto logger = std::make_shared<spdlog::logger>(service, sink);
  logger->set_pattern(journal ? "[%n] %v" : "%Y-%m-%d %H:%M:%S.%e %^%-5l%$ [%n] %v");
  logger->set_level(level);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
}

}  // namespace egomi
