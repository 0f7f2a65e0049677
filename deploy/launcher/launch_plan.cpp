// parse_role, start_order and load_launch_plan (launch_plan.hpp).
#include "deploy/launcher/launch_plan.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace egomi::launch {

namespace fs = std::filesystem;

namespace {

std::string read_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw UnitFileError("cannot read " + what + " " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::vector<std::string> parse_role(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::vector<std::string> units;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string unit, extra;
    if (!(words >> unit)) continue;
    if (words >> extra) {
      throw UnitFileError(path + ":" + std::to_string(n) + ": one unit per line, found '" + unit + " " + extra + "'");
    }
    const bool service = unit.size() > 8 && unit.compare(unit.size() - 8, 8, ".service") == 0;
    if (!service || unit.find('/') != std::string::npos) {
      throw UnitFileError(path + ":" + std::to_string(n) + ": expected a unit name NAME.service, found '" + unit + "'");
    }
    if (std::find(units.begin(), units.end(), unit) != units.end()) {
      throw UnitFileError(path + ":" + std::to_string(n) + ": " + unit + " is listed twice");
    }
    units.push_back(unit);
  }
  if (units.empty()) throw UnitFileError(path + ": the role lists no units");
  return units;
}

std::string unit_file_name(const std::string& unit) {
  const auto at = unit.find('@');
  const auto dot = unit.rfind('.');
  if (at == std::string::npos || dot == std::string::npos || dot < at) return unit;
  return unit.substr(0, at + 1) + unit.substr(dot);
}

std::string unit_instance(const std::string& unit) {
  const auto at = unit.find('@');
  const auto dot = unit.rfind('.');
  if (at == std::string::npos || dot == std::string::npos || dot < at) return "";
  return unit.substr(at + 1, dot - at - 1);
}

std::string short_name(const std::string& unit) {
  std::string s = unit;
  if (s.size() > 8 && s.compare(s.size() - 8, 8, ".service") == 0) s.resize(s.size() - 8);
  if (s.rfind("egomi_", 0) == 0) s = s.substr(6);
  return s;
}

std::vector<std::size_t> start_order(const std::vector<std::string>& units,
                                     const std::vector<std::vector<std::size_t>>& after) {
  const std::size_t n = units.size();
  std::vector<bool> placed(n, false);
  std::vector<std::size_t> order;
  while (order.size() < n) {
    bool progress = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (placed[i]) continue;
      const bool ready = std::all_of(after[i].begin(), after[i].end(), [&](std::size_t d) { return placed[d]; });
      if (!ready) continue;
      placed[i] = true;
      order.push_back(i);
      progress = true;
      break;  // restart from the top: keeps the given order wherever dependencies allow
    }
    if (!progress) {
      std::string cycle;
      for (std::size_t i = 0; i < n; ++i) {
        if (!placed[i]) cycle += (cycle.empty() ? "" : ", ") + units[i];
      }
      throw UnitFileError("After= ordering cycle between " + cycle);
    }
  }
  return order;
}

LaunchPlan load_launch_plan(const PlanOptions& o) {
  LaunchPlan plan;
  const bool is_path = o.role.find('/') != std::string::npos ||
                       (o.role.size() > 5 && o.role.compare(o.role.size() - 5, 5, ".role") == 0);
  plan.role_path = is_path ? o.role : (fs::path(o.share_dir) / "roles" / (o.role + ".role")).string();
  plan.role = fs::path(plan.role_path).stem().string();
  if (!fs::is_regular_file(plan.role_path)) {
    std::string known;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(o.share_dir) / "roles", ec)) {
      if (e.path().extension() == ".role") known += (known.empty() ? "" : " ") + e.path().stem().string();
    }
    throw UnitFileError("unknown role '" + o.role + "': no " + plan.role_path +
                        (known.empty() ? "" : " (roles: " + known + ")"));
  }
  const auto names = parse_role(read_file(plan.role_path, "role file"), plan.role_path);

  std::vector<PlannedUnit> units;
  for (const auto& unit : names) {
    const std::string path = (fs::path(o.share_dir) / "systemd" / unit_file_name(unit)).string();
    if (!fs::is_regular_file(path)) {
      throw UnitFileError(plan.role_path + ": role " + plan.role + " names " + unit + " but " + path + " does not exist");
    }
    PlannedUnit p;
    p.unit = unit;
    p.name = short_name(unit);
    p.file = parse_unit_file(read_file(path, "unit file"), path);
    p.argv = resolve_command(p.file, CommandContext{unit_instance(unit), o.bin_dir, o.config});
    units.push_back(std::move(p));
  }
  std::vector<std::vector<std::size_t>> after(units.size());
  for (std::size_t i = 0; i < units.size(); ++i) {
    for (auto a : units[i].file.after) {
      for (auto pos = a.find("%i"); pos != std::string::npos; pos = a.find("%i", pos)) {
        a.replace(pos, 2, unit_instance(units[i].unit));
      }
      const auto it = std::find(names.begin(), names.end(), a);
      if (it != names.end()) after[i].push_back(static_cast<std::size_t>(it - names.begin()));
    }
  }
  const auto order = start_order(names, after);
  std::vector<std::size_t> position(units.size());
  for (std::size_t k = 0; k < order.size(); ++k) position[order[k]] = k;
  for (std::size_t k = 0; k < order.size(); ++k) {
    PlannedUnit p = units[order[k]];
    p.after.clear();
    for (std::size_t d : after[order[k]]) p.after.push_back(position[d]);
    plan.units.push_back(std::move(p));
  }
  return plan;
}

}  // namespace egomi::launch
