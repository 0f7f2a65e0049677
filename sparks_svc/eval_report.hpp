// The outputs of ./egomi sparks eval: a table on stdout, a JSON file and an SVG plot (recall
// per method and lookback window, and a timeline of the first episode: when the side table
// is in view, the decision steps, and when each method's memory holds a table frame).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "sparks_svc/memory_eval.hpp"

namespace egomi::sparks {

std::string eval_table(const EvalResult& result);
nlohmann::json eval_json(const EvalResult& result);
std::string eval_svg(const EvalResult& result);

}  // namespace egomi::sparks
