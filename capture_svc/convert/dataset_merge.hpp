// `./egomi dataset merge OUT SHARD...`: joins datasets converted with `--shard i/N` (on one
// machine or many) into one. The shards' staged episodes are linked (or copied across file
// systems) into OUT's staging area and OUT is published like a single run, so indices are
// consistent and the result equals a conversion of all raw episodes at once. The shards must
// have been converted with the same settings; a raw episode in two shards is an error.
// OUT gets a conversion report joining the shards' reports.
//
// Threading: blocks; one merge per OUT at a time.
#pragma once

#include <string>
#include <vector>

#include "capture_svc/convert/dataset_publish.hpp"

namespace egomi::convert {

struct MergeResult {
  bool ok = false;
  std::string error;
  PublishResult published;
};

MergeResult merge_datasets(const std::string& out, const std::vector<std::string>& shards);

}  // namespace egomi::convert
