// The episode summary as terminal text (the table `./egomi demo` ends with) and as JSON
// (summary.json next to the HTML report, for scripts and CI).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "deploy/episode/episode_summary.hpp"

namespace egomi::episode {

std::string summary_text(const Summary& summary);
nlohmann::json summary_json(const Summary& summary);

}  // namespace egomi::episode
