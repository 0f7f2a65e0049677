// The conversion run: discovery, sharding, parallel conversion, publish, report.
#include "capture_svc/convert/convert_run.hpp"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <semaphore>
#include <thread>

#include "capture_svc/convert/conversion_report.hpp"
#include "capture_svc/convert/file_util.hpp"
#include "capture_svc/convert/progress.hpp"
#include "capture_svc/convert/raw_episode.hpp"

namespace egomi::convert {
namespace fs = std::filesystem;
using nlohmann::json;

std::optional<Shard> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  try {
    std::size_t a = 0, b = 0;
    const int i = std::stoi(text.substr(0, slash), &a);
    const int n = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1 || n < 1 || i < 0 || i >= n) return std::nullopt;
    return Shard{i, n};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::vector<std::string> shard_share(const std::vector<std::string>& sorted, Shard s) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(s.count)) == s.index) out.push_back(sorted[i]);
  }
  return out;
}

RunResult run_conversion(const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r;
  if (!fs::is_directory(o.raw_dir)) {
    r.error = o.raw_dir + ": not a folder of raw episodes";
    return r;
  }
  std::error_code ec;
  fs::create_directories(o.dataset + "/.egomi", ec);
  if (ec) {
    r.error = o.dataset + ": " + ec.message();
    return r;
  }
  // One dataset, one set of settings: refuse to mix a resumed run with other settings.
  const std::string fingerprint = settings_fingerprint(o.settings);
  const std::string settings_file = o.dataset + "/.egomi/settings.json";
  if (auto previous = read_json_file(settings_file)) {
    if (*previous != json::parse(fingerprint)) {
      r.error = o.dataset + " was converted with other settings (" + previous->dump() + "); now " + fingerprint +
                ". Convert into a new folder, or use the same settings to resume.";
      return r;
    }
  } else if (std::string err = write_file_atomic(settings_file, json::parse(fingerprint).dump(1) + "\n"); !err.empty()) {
    r.error = err;
    return r;
  }

  const std::vector<std::string> all = discover_raw_episodes(o.raw_dir);
  const std::vector<std::string> mine = shard_share(all, o.shard);
  r.outcomes.resize(mine.size());
  Progress progress(o.progress_out, o.interactive, mine.size());
  std::atomic<std::size_t> next{0};
  std::counting_semaphore<> video_slots(std::max(1, o.jobs));
  auto worker = [&] {
    for (std::size_t i = next++; i < mine.size(); i = next++) {
      r.outcomes[i] = convert_episode(mine[i], o.dataset, o.settings, &video_slots);
      progress.episode_done(r.outcomes[i]);
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(1, mine.size()))));
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  progress.finish();

  bool failed = false;
  for (const EpisodeOutcome& e : r.outcomes) failed = failed || e.kind == OutcomeKind::kFailed;
  r.published = publish_dataset(o.dataset, list_staged(o.dataset));
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ReportInput in{o.raw_dir, o.dataset, o.shard.index, o.shard.count, all.size(), fingerprint, r.wall_s};
  r.report = build_report(in, r.outcomes, r.published);
  if (std::string err = write_report(o.dataset, r.report); !err.empty()) {
    r.error = err;
    return r;
  }
  if (!r.published.ok) {
    r.error = "publish: " + r.published.error;
    return r;
  }
  if (failed) {
    r.error = "some episodes could not be written (see the FAILED lines); run again to retry them";
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace egomi::convert
