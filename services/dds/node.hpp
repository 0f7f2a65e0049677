// A service's DDS node: its participant, its health reporter and systemd notifier, and
// typed writer/reader factories. One per process.
//
// Threading: factories may be called from any thread; see Writer and Reader for theirs.
// Destroy every writer and reader before the node, or keep them in the same scope: the
// participant itself lives until the last of them is gone.
#pragma once

#include <memory>
#include <string>

#include "services/core/systemd_notify.hpp"
#include "services/dds/health_reporter.hpp"
#include "services/dds/participant.hpp"
#include "services/dds/reader.hpp"
#include "services/dds/writer.hpp"

namespace egomi::dds {

struct NodeOptions {
  std::string service;               // instance name, used in health and participant name
  ParticipantOptions participant;
  double health_period_s = 1.0;
};

class Node {
 public:
  explicit Node(NodeOptions options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  template <class T>
  std::unique_ptr<Writer<T>> writer(const std::string& topic, QosProfile profile,
                                    const EndpointOptions& options = {}) {
    return std::make_unique<Writer<T>>(participant_, topic, profile, options);
  }

  template <class T>
  std::unique_ptr<Reader<T>> reader(const std::string& topic, QosProfile profile,
                                    typename Reader<T>::Callback on_sample,
                                    const EndpointOptions& options = {},
                                    ReaderCallbacks callbacks = {}) {
    return std::make_unique<Reader<T>>(participant_, topic, profile, std::move(on_sample),
                                       options, std::move(callbacks));
  }

  // Marks the service ACTIVE on the health topic and tells systemd READY=1.
  void ready();

  HealthReporter& health() { return *health_; }
  const SystemdNotifier& systemd() const { return notifier_; }
  const std::shared_ptr<Participant>& participant() const { return participant_; }
  const std::string& service() const { return options_.service; }

 private:
  NodeOptions options_;
  SystemdNotifier notifier_;
  std::shared_ptr<Participant> participant_;
  std::unique_ptr<HealthReporter> health_;
};

}  // namespace egomi::dds
