// Internal (not public API): "did you mean" suggestions for misspelt keys, section names
// and enum values, by optimal-string-alignment edit distance (insertions, deletions,
// substitutions and adjacent transpositions each cost 1), ignoring ASCII case.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace egomi::config::detail {

std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to word, if within max(1, longer length / 3) edits and not equal
// to word; ties go to the earlier candidate. Empty when nothing is close.
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" for the closest match, or "" when there is none.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace egomi::config::detail
