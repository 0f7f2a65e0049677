// Implementation of Node.
#include "services/dds/node.hpp"

#include <spdlog/spdlog.h>

namespace egomi::dds {

Node::Node(NodeOptions options) : options_(std::move(options)) {
  if (options_.participant.name.empty() || options_.participant.name == "egomi") {
    options_.participant.name = options_.service;
  }
  participant_ = Participant::create(options_.participant);
  health_ = std::make_unique<HealthReporter>(participant_, options_.service,
                                             options_.health_period_s, notifier_);
  spdlog::info("DDS node '{}' on domain {} (profile {}, topics under '{}')", options_.service,
               options_.participant.domain_id, options_.participant.participant_profile,
               options_.participant.topic_prefix);
}

Node::~Node() {
  notifier_.stopping();
  health_->set_state(egomi::msg::LIFECYCLE_FINALIZED);
  health_->publish_now();
  health_.reset();
}

void Node::ready() {
  health_->set_state(egomi::msg::LIFECYCLE_ACTIVE);
  health_->publish_now();
  notifier_.ready();
}

}  // namespace egomi::dds
