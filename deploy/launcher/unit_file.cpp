// parse_unit_file, parse_time_span_s, resolve_command (unit_file.hpp).
#include "deploy/launcher/unit_file.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

namespace egomi::launch {

namespace {

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw UnitFileError(path + ":" + std::to_string(line) + ": " + what);
}

double time_span(const std::string& path, int line, const std::string& key, const std::string& value) {
  const auto s = parse_time_span_s(value);
  if (!s) fail(path, line, key + "=: expected a time span such as 3s, 500ms or 1min, found '" + value + "'");
  return *s;
}

int integer(const std::string& path, int line, const std::string& key, const std::string& value, int min_value,
            int max_value) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(value, &used, 10);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || v < min_value || v > max_value) {
    fail(path, line, key + "=: expected an integer in [" + std::to_string(min_value) + ", " +
                         std::to_string(max_value) + "], found '" + value + "'");
  }
  return v;
}

void service_key(UnitFile& u, int line, const std::string& key, const std::string& value) {
  const std::string& path = u.path;
  if (key == "Type") {
    if (value == "notify") u.type = StartType::kNotify;
    else if (value == "exec") u.type = StartType::kExec;
    else if (value == "simple") u.type = StartType::kSimple;
    else fail(path, line, "Type=: the launcher supports notify, exec and simple, found '" + value + "'");
  } else if (key == "ExecStart") {
    if (value.empty()) fail(path, line, "ExecStart= is empty");
    if (!u.exec_start.empty()) fail(path, line, "a second ExecStart= (only Type=oneshot may have several)");
    u.exec_start = value;
    u.exec_start_line = line;
  } else if (key == "Environment") {
    for (const auto& w : words(value)) {
      if (w.rfind("EGOMI_CONFIG=", 0) == 0) u.egomi_config = w.substr(13);
    }
  } else if (key == "WatchdogSec") {
    u.watchdog_s = time_span(path, line, key, value);
  } else if (key == "Restart") {
    if (value == "no") u.restart = RestartPolicy::kNo;
    else if (value == "on-failure") u.restart = RestartPolicy::kOnFailure;
    else if (value == "always") u.restart = RestartPolicy::kAlways;
    else fail(path, line, "Restart=: the launcher supports no, on-failure and always, found '" + value + "'");
  } else if (key == "RestartSec") {
    u.restart_s = time_span(path, line, key, value);
  } else if (key == "RestartPreventExitStatus") {
    if (value.empty()) u.restart_prevent_exit_status.clear();
    for (const auto& w : words(value)) {
      u.restart_prevent_exit_status.push_back(integer(path, line, key, w, 0, 255));
    }
  } else if (key == "TimeoutStartSec") {
    u.timeout_start_s = time_span(path, line, key, value);
  } else if (key == "TimeoutStopSec") {
    u.timeout_stop_s = time_span(path, line, key, value);
  } else if (key == "TimeoutSec") {
    u.timeout_start_s = u.timeout_stop_s = time_span(path, line, key, value);
  }
}

void unit_key(UnitFile& u, int line, const std::string& key, const std::string& value) {
  if (key == "After") {
    if (value.empty()) u.after.clear();
    for (const auto& w : words(value)) u.after.push_back(w);
  } else if (key == "StartLimitIntervalSec") {
    u.start_limit_interval_s = time_span(u.path, line, key, value);
  } else if (key == "StartLimitBurst") {
    u.start_limit_burst = integer(u.path, line, key, value, 0, 1'000'000);
  }
}

}  // namespace

std::optional<double> parse_time_span_s(const std::string& text) {
  const std::string t = trim(text);
  if (t == "infinity") return 0.0;
  if (t.empty()) return std::nullopt;
  static const std::pair<const char*, double> kUnits[] = {
      {"us", 1e-6}, {"usec", 1e-6}, {"ms", 1e-3}, {"msec", 1e-3}, {"s", 1.0}, {"sec", 1.0},
      {"second", 1.0}, {"seconds", 1.0}, {"m", 60.0}, {"min", 60.0}, {"minutes", 60.0},
      {"h", 3600.0}, {"hr", 3600.0}, {"hour", 3600.0}, {"hours", 3600.0}};
  double total_s = 0.0;
  std::size_t i = 0;
  while (i < t.size()) {
    while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
    if (i == t.size()) break;
    std::size_t start = i;
    while (i < t.size() && (std::isdigit(static_cast<unsigned char>(t[i])) || t[i] == '.')) ++i;
    if (i == start) return std::nullopt;
    double number = 0.0;
    try {
      number = std::stod(t.substr(start, i - start));
    } catch (const std::exception&) {
      return std::nullopt;
    }
    while (i < t.size() && t[i] == ' ') ++i;
    start = i;
    while (i < t.size() && std::isalpha(static_cast<unsigned char>(t[i]))) ++i;
    const std::string unit = t.substr(start, i - start);
    double scale = 0.0;
    if (unit.empty()) {
      scale = 1.0;
    } else {
      for (const auto& [name, s] : kUnits) {
        if (unit == name) scale = s;
      }
      if (scale == 0.0) return std::nullopt;
    }
    total_s += number * scale;
  }
  if (!std::isfinite(total_s)) return std::nullopt;
  return total_s;
}

UnitFile parse_unit_file(const std::string& text, const std::string& path) {
  UnitFile u;
  u.path = path;
  std::istringstream in(text);
  std::string section;
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const int first_line = line_no;
    std::string line = trim(raw);
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    while (!line.empty() && line.back() == '\\') {  // continuation
      line.pop_back();
      std::string next;
      if (!std::getline(in, next)) break;
      ++line_no;
      next = trim(next);
      if (!next.empty() && (next[0] == '#' || next[0] == ';')) continue;
      line += " " + next;
    }
    if (line[0] == '[') {
      if (line.back() != ']' || line.size() < 3) fail(path, first_line, "malformed section header '" + line + "'");
      section = line.substr(1, line.size() - 2);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos || eq == 0) {
      fail(path, first_line, "expected KEY=VALUE or [Section], found '" + line + "'");
    }
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    for (char c : key) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') {
        fail(path, first_line, "malformed key '" + key + "'");
      }
    }
    if (section.empty()) fail(path, first_line, "'" + key + "=' before any [Section]");
    if (section == "Service") service_key(u, first_line, key, value);
    else if (section == "Unit") unit_key(u, first_line, key, value);
  }
  if (u.exec_start.empty()) throw UnitFileError(path + ": no ExecStart= in [Service]");
  return u;
}

std::vector<std::string> resolve_command(const UnitFile& unit, const CommandContext& context) {
  const std::string& path = unit.path;
  const int line = unit.exec_start_line;
  if (unit.exec_start.empty()) throw UnitFileError(path + ": no ExecStart= in [Service]");
  const char first = unit.exec_start[0];
  if (first == '-' || (first == '@' && unit.exec_start.rfind("@BINDIR@", 0) != 0) || first == '+' || first == '!' || first == ':') {
    fail(path, line, std::string("ExecStart=: prefix '") + first + "' is not supported by the launcher");
  }
  std::vector<std::string> argv;
  for (auto w : words(unit.exec_start)) {
    if (w.find_first_of("\"'") != std::string::npos) {
      fail(path, line, "ExecStart=: quoting is not supported by the launcher (plain words only): '" + w + "'");
    }
    std::string out;
    for (std::size_t i = 0; i < w.size();) {
      if (w.compare(i, 8, "@BINDIR@") == 0) {
        out += context.bin_dir;
        i += 8;
      } else if (w[i] == '%') {
        if (i + 1 >= w.size()) fail(path, line, "ExecStart=: '%' at the end of '" + w + "'");
        const char spec = w[i + 1];
        if (spec == 'i') out += context.instance;
        else if (spec == '%') out += '%';
        else fail(path, line, std::string("ExecStart=: specifier %") + spec + " is not supported by the launcher");
        i += 2;
      } else if (w.compare(i, 15, "${EGOMI_CONFIG}") == 0 || w.compare(i, 13, "$EGOMI_CONFIG") == 0) {
        const auto& config = context.config ? context.config : unit.egomi_config;
        if (!config) fail(path, line, "ExecStart= uses ${EGOMI_CONFIG} but the unit sets no Environment=EGOMI_CONFIG= (give --config FILE)");
        out += *config;
        i += w.compare(i, 2, "${") == 0 ? 15 : 13;
      } else if (w[i] == '$') {
        fail(path, line, "ExecStart=: only ${EGOMI_CONFIG} may be expanded by the launcher, found '" + w + "'");
      } else {
        out += w[i++];
      }
    }
    argv.push_back(out);
  }
  return argv;
}

}  // namespace egomi::launch
