// The systemd unit-file subset the foreground launcher understands (docs/deploy.md, "Running in
// the foreground"). Pure: text in, plain structs out; no file system, no processes.
//
// parse_unit_file() reads the syntax ([Section], KEY=VALUE, '#'/';' comments, '\' continuation)
// and the directives the launcher acts on; everything else (User=, hardening, ExecStartPre=) is
// accepted and ignored, as in the foreground it has no meaning. resolve_command() turns
// ExecStart= into argv for one instance. Errors throw UnitFileError naming file:line.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace egomi::launch {

class UnitFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class StartType { kSimple, kExec, kNotify };
enum class RestartPolicy { kNo, kOnFailure, kAlways };

// One unit file as written (a template `name@.service` keeps `%i` unexpanded).
struct UnitFile {
  std::string path;                      // for messages
  StartType type = StartType::kSimple;   // Type=
  std::string exec_start;                // ExecStart=, as written
  int exec_start_line = 0;
  std::optional<std::string> egomi_config;  // Environment=EGOMI_CONFIG=
  std::vector<std::string> after;        // After=, every word of every line
  double watchdog_s = 0.0;               // WatchdogSec=, 0: off
  RestartPolicy restart = RestartPolicy::kNo;
  double restart_s = 0.1;                // RestartSec= (systemd's default 100 ms)
  std::vector<int> restart_prevent_exit_status;  // RestartPreventExitStatus= (numbers only)
  double timeout_start_s = 90.0;         // TimeoutStartSec= (0 or infinity: none)
  double timeout_stop_s = 90.0;          // TimeoutStopSec=
  double start_limit_interval_s = 10.0;  // StartLimitIntervalSec=
  int start_limit_burst = 5;             // StartLimitBurst=
};

// Parses `text` (the contents of the file `path`). Throws UnitFileError("path:line: ...").
UnitFile parse_unit_file(const std::string& text, const std::string& path);

// A systemd time span: "3s", "500ms", "1min 30s", "2" (seconds), "infinity" (-> 0: none).
// nullopt when malformed.
std::optional<double> parse_time_span_s(const std::string& text);

// What resolve_command substitutes.
struct CommandContext {
  std::string instance;  // %i (empty for a plain unit)
  std::string bin_dir;   // @BINDIR@
  std::optional<std::string> config;  // ${EGOMI_CONFIG}; nullopt: the unit's own Environment=
};

// ExecStart= split into argv (plain words: no quotes, no prefix characters), with `@BINDIR@`,
// `%i`, `%%` and `${EGOMI_CONFIG}` / `$EGOMI_CONFIG` replaced. Throws UnitFileError (file:line)
// for a missing ExecStart=, unsupported syntax, or ${EGOMI_CONFIG} with no value.
std::vector<std::string> resolve_command(const UnitFile& unit, const CommandContext& context);

}  // namespace egomi::launch
