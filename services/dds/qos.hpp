// Named QoS profiles of the stack's topics. Each maps to a data_writer and a data_reader
// profile of the same name in deploy/dds/egomi_profiles.xml, so a deployment can retune QoS
// without rebuilding.
#pragma once

#include <string_view>

namespace egomi::dds {

enum class QosProfile {
  kSensor,     // best effort, volatile, keep last: state streams, health
  kCommand,    // reliable, volatile, keep last 1, with a per-topic deadline
  kLatched,    // reliable, transient local, keep last 1: e-stop, slowly changing state
  kImage,      // best effort, data-sharing: zero-copy loans between processes on one host
  kImageCopy,  // like kImage with data-sharing off: the serialised copy path
  kStock,      // Fast DDS's default QoS, data-sharing off: the baseline of benchmarks
};

constexpr std::string_view profile_name(QosProfile profile) {
  switch (profile) {
    case QosProfile::kSensor: return "egomi.sensor";
    case QosProfile::kCommand: return "egomi.command";
    case QosProfile::kLatched: return "egomi.latched";
    case QosProfile::kImage: return "egomi.image";
    case QosProfile::kImageCopy: return "egomi.image.copy";
    case QosProfile::kStock: return "egomi.stock";
  }
  return "egomi.sensor";
}

// Per-endpoint settings on top of the profile.
struct EndpointOptions {
  // Deadline period in seconds; 0 keeps the profile's (none). A reader whose writer misses
  // it gets on_deadline_missed: the fast way to notice a dead publisher (PROTOCOLS.md §6).
  double deadline_s = 0.0;
};

}  // namespace egomi::dds
