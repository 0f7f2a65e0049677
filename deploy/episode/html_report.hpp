// The HTML report of one episode: verdict, checks, the summary and SVG plots (tracking
// errors, the right hand and the head against the demonstration, inference latency, control
// intervals). One self-contained file, viewable offline.
#pragma once

#include <string>

#include "deploy/episode/episode_summary.hpp"

namespace egomi::episode {

std::string html_report(const Summary& summary, const Thresholds& thresholds, const std::string& title);

}  // namespace egomi::episode
