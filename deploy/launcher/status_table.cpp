// shown_state and format_status_table (status_table.hpp).
#include "deploy/launcher/status_table.hpp"

#include <algorithm>
#include <cstdio>

namespace egomi::launch {

namespace {

std::string fixed(double v, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string uptime(double s) {
  const long t = static_cast<long>(s);
  char buffer[48];
  if (t < 60) std::snprintf(buffer, sizeof buffer, "%lds", t);
  else if (t < 3600) std::snprintf(buffer, sizeof buffer, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  return buffer;
}

}  // namespace

std::string shown_state(const HealthRecord& r, int64_t now_ns, double stale_s) {
  return static_cast<double>(now_ns - r.received_ns) * 1e-9 > stale_s ? "LOST" : r.state;
}

std::string format_status_table(const std::vector<HealthRecord>& records, int64_t now_ns, double stale_s) {
  std::vector<const HealthRecord*> sorted;
  for (const auto& r : records) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) {
    return a->service != b->service ? a->service < b->service : a->host < b->host;
  });
  std::vector<std::vector<std::string>> rows = {
      {"SERVICE", "HOST", "PID", "STATE", "UPTIME", "LOOPS (rate/target Hz, p99 ms)", "ERRORS", "MESSAGE"}};
  for (const auto* r : sorted) {
    std::string loops;
    for (const auto& l : r->loops) {
      if (!loops.empty()) loops += "  ";
      loops.append(l.name).append(" ").append(fixed(l.rate_hz, 1));
      if (l.target_rate_hz > 0) loops.append("/").append(fixed(l.target_rate_hz, 0));
      loops.append(" ").append(fixed(l.latency_p99_ms, 2)).append("ms");
    }
    std::string errors = std::to_string(r->error_total);
    if (r->error_total > 0 && !r->top_error.empty()) {
      errors += " (" + r->top_error + "=" + std::to_string(r->top_error_count) + ")";
    }
    rows.push_back({r->service, r->host, std::to_string(r->pid), shown_state(*r, now_ns, stale_s),
                    uptime(r->uptime_s), loops.empty() ? "-" : loops, errors, r->message.empty() ? "-" : r->message});
  }
  std::vector<std::size_t> width(rows[0].size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c + 1 < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(width[c] - row[c].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  if (records.empty()) out += "(no service seen on health yet)\n";
  return out;
}

}  // namespace egomi::launch
