// What `egomi_launch` starts: a role's units (SHARE/roles/NAME.role, one unit per line) read from
// SHARE/systemd the way `./egomi install-systemd` resolves them (`name@inst.service` from the
// template `name@.service`), with argv resolved and a start order that honours After= between
// units of the set (other After= targets are ignored, as systemd does for units not started).
// parse_role and start_order are pure; load_launch_plan reads the files.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "deploy/launcher/unit_file.hpp"

namespace egomi::launch {

struct PlannedUnit {
  std::string unit;                 // egomi_gripper_driver@left.service
  std::string name;                 // gripper_driver@left: log file, terminal prefix
  UnitFile file;
  std::vector<std::string> argv;    // resolved ExecStart=
  std::vector<std::size_t> after;   // indices (into LaunchPlan::units) this unit starts after
};

struct LaunchPlan {
  std::string role;                 // the role's name (file name without .role)
  std::string role_path;
  std::vector<PlannedUnit> units;   // in start order
};

// The units of a role file: one per line, '#' comments and blank lines skipped. Throws
// UnitFileError (path:line) for a line that is not one `*.service` name.
std::vector<std::string> parse_role(const std::string& text, const std::string& path);

// `egomi_x@left.service` -> `egomi_x@.service`; a plain unit is its own file.
std::string unit_file_name(const std::string& unit);
// `egomi_x@left.service` -> `left`; "" for a plain unit.
std::string unit_instance(const std::string& unit);
// `egomi_x@left.service` -> `x@left`.
std::string short_name(const std::string& unit);

// Start order for units whose dependencies are `after[i]` (indices): a unit comes after each
// of its dependencies, otherwise in the given order. Throws UnitFileError naming a cycle.
std::vector<std::size_t> start_order(const std::vector<std::string>& units,
                                     const std::vector<std::vector<std::size_t>>& after);

struct PlanOptions {
  std::string share_dir;                 // holds roles/ and systemd/
  std::string role;                      // a NAME under share/roles, or a path to a .role file
  std::string bin_dir;                   // @BINDIR@
  std::optional<std::string> config;     // replaces ${EGOMI_CONFIG} in every unit
};

// Reads the role and its units. Throws UnitFileError with the file (and line) at fault.
LaunchPlan load_launch_plan(const PlanOptions& options);

}  // namespace egomi::launch
