// Logging to stderr with levels (spdlog). Under systemd (JOURNAL_STREAM set) each line
// carries the sd-daemon priority prefix "<N>" so journald keeps the level, and the
// timestamp is left to journald.
#pragma once

#include <spdlog/spdlog.h>

#include <string>
#include <string_view>

namespace egomi {

// Parses "trace|debug|info|warn|error|critical|off"; throws std::invalid_argument naming
// the accepted values otherwise.
spdlog::level::level_enum parse_log_level(std::string_view text);

// Installs the process-wide default logger named `service`. Call once, early in main.
void init_logging(const std::string& service, spdlog::level::level_enum level);

}  // namespace egomi
