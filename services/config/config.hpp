// Umbrella header of the configuration library: validated YAML config files for every
// EgoMI service. See services/config/README.md for the file shape and validation rules.
#pragma once

#include "services/config/config_error.hpp"
#include "services/config/config_file.hpp"
#include "services/config/range.hpp"
#include "services/config/section.hpp"
#include "services/config/value_types.hpp"
