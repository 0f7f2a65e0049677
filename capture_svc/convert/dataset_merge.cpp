// Merging sharded datasets (dataset_merge.hpp).
#include "capture_svc/convert/dataset_merge.hpp"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "capture_svc/convert/conversion_report.hpp"
#include "capture_svc/convert/episode_converter.hpp"
#include "capture_svc/convert/file_util.hpp"

namespace egomi::convert {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
std::string link_tree(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(from, ec)) {
    if (!e.is_regular_file()) continue;
    const fs::path target = to / fs::relative(e.path(), from);
    if (std::string err = link_or_copy(e.path().string(), target.string()); !err.empty()) return err;
  }
  return ec ? from.string() + ": " + ec.message() : std::string();
}
}  // namespace

MergeResult merge_datasets(const std::string& out, const std::vector<std::string>& shards) {
  MergeResult r;
  if (shards.empty()) {
    r.error = "no shard datasets given";
    return r;
  }
  std::optional<json> settings;
  std::string settings_from;
  for (const std::string& s : shards) {
    auto j = read_json_file(s + "/.egomi/settings.json");
    if (!j) {
      r.error = s + ": not a dataset made by ./egomi convert (no .egomi/settings.json)";
      return r;
    }
    if (settings && *settings != *j) {
      r.error = s + " was converted with settings " + j->dump() + ", " + settings_from + " with " + settings->dump();
      return r;
    }
    settings = *j;
    settings_from = s;
  }
  if (auto existing = read_json_file(out + "/.egomi/settings.json"); existing && *existing != *settings) {
    r.error = out + " holds a dataset converted with other settings (" + existing->dump() + ")";
    return r;
  }
  std::error_code ec;
  fs::create_directories(staging_dir(out), ec);
  if (std::string err = write_file_atomic(out + "/.egomi/settings.json", settings->dump(1) + "\n"); !err.empty()) {
    r.error = err;
    return r;
  }
  for (const std::string& s : shards) {
    for (const std::string& staged : list_staged(s)) {
      const std::string name = fs::path(staged).filename().string();
      const std::string target = staged_episode_dir(out, name);
      if (fs::exists(target) && fs::canonical(target) != fs::canonical(staged)) {
        // Same raw episode in two shards, or already merged: identical content is fine.
        const auto a = read_json_file(target + "/episode.json"), b = read_json_file(staged + "/episode.json");
        if (!a || !b || (*a)["raw_path"] != (*b)["raw_path"] || (*a)["frames"] != (*b)["frames"]) {
          r.error = "raw episode " + name + " is in two shards with different content (" + s + ")";
          return r;
        }
        continue;
      }
      const std::string tmp = target + ".tmp";
      fs::remove_all(tmp, ec);
      if (std::string err = link_tree(staged, tmp); !err.empty()) {
        r.error = err;
        return r;
      }
      if (std::string err = rename_synced(tmp, target); !err.empty()) {
        r.error = err;
        return r;
      }
    }
    for (const auto& e : fs::directory_iterator(s + "/.egomi/rejected", ec)) {
      if (std::string err = link_or_copy(e.path().string(), out + "/.egomi/rejected/" + e.path().filename().string());
          !err.empty()) {
        r.error = err;
        return r;
      }
    }
  }
  r.published = publish_dataset(out, list_staged(out));
  if (!r.published.ok) {
    r.error = "publish: " + r.published.error;
    return r;
  }
  std::vector<json> reports;
  for (const std::string& s : shards) {
    if (auto j = read_json_file(s + "/conversion_report.json")) reports.push_back(std::move(*j));
  }
  if (std::string err = write_report(out, merge_reports(reports, out, r.published)); !err.empty()) {
    r.error = err;
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace egomi::convert
