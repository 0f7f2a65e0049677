// Implementation of Participant: profile loading, participant, publisher/subscriber, topics.
#include "services/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastrtps/types/TypesBase.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "services/core/share_dir.hpp"
#include "services/dds/dds_error.hpp"

namespace egomi::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string default_profiles_file() {
  if (const char* env = std::getenv("EGOMI_DDS_PROFILES"); env != nullptr && *env != '\0') {
    return env;
  }
  return (share_dir() / "dds" / "egomi_profiles.xml").string();
}

namespace {

void load_profiles_once(const std::string& file) {
  static std::mutex mutex;
  static std::string loaded;
  std::lock_guard lock(mutex);
  if (loaded == file) return;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Honour a user's FASTRTPS_DEFAULT_PROFILES_FILE as Fast DDS would, then ours on top.
  factory->load_profiles();
  if (!std::filesystem::exists(file)) {
    throw DdsError("DDS profiles file not found: " + file +
                   " (set --dds-profiles, $EGOMI_DDS_PROFILES or common.dds.profiles_file)");
  }
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS profiles file could not be parsed: " + file +
                   " (Fast DDS printed the reason above)");
  }
  loaded = file;
}

std::string guid_text(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

}  // namespace

// Remote participants coming and going and, with DDS Security, authenticated or refused: the
// first thing to look at when two services do not see each other (docs/troubleshooting.md).
// Fast DDS 2.9 reports a secure participant as discovered before its handshake; one that is
// discovered but never authenticated nor refused is a handshake that hangs (docs/security.md).
class Participant::Events : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant* /*self*/,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const std::string name(info.info.m_participantName.c_str());
    const std::string guid = guid_text(info.info.m_guid);
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT: spdlog::debug("DDS: participant '{}' ({}) discovered", name, guid); break;
      case Status::CHANGED_QOS_PARTICIPANT: break;
      case Status::REMOVED_PARTICIPANT: spdlog::debug("DDS: participant '{}' ({}) left", name, guid); break;
      case Status::DROPPED_PARTICIPANT:
        spdlog::info("DDS: participant '{}' ({}) dropped: no announcement within its lease", name, guid);
        break;
    }
  }

  void onParticipantAuthentication(fdds::DomainParticipant* /*self*/,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
    if (info.status == Status::AUTHORIZED_PARTICIPANT) {
      spdlog::debug("DDS Security: participant {} authenticated", guid_text(info.guid));
    } else {
      spdlog::warn("DDS Security: participant {} failed authentication or its permissions; ignored",
                   guid_text(info.guid));
    }
  }
};

Participant::Participant(ParticipantOptions options) : options_(std::move(options)) {}

std::shared_ptr<Participant> Participant::create(const ParticipantOptions& options) {
  std::shared_ptr<Participant> self(new Participant(options));
  if (self->options_.profiles_file.empty()) self->options_.profiles_file = default_profiles_file();
  load_profiles_once(self->options_.profiles_file);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(self->options_.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS participant profile '" + self->options_.participant_profile +
                   "' is not defined in " + self->options_.profiles_file);
  }
  qos.name(self->options_.name);
  self->events_ = std::make_unique<Events>();
  self->participant_ = factory->create_participant(self->options_.domain_id, qos, self->events_.get(),
                                                   fdds::StatusMask::none());
  if (self->participant_ == nullptr) {
    throw DdsError("could not create the DDS participant on domain " +
                   std::to_string(self->options_.domain_id) + " with profile '" +
                   self->options_.participant_profile + "'");
  }
  self->publisher_ = self->participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  self->subscriber_ = self->participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (self->publisher_ == nullptr || self->subscriber_ == nullptr) {
    throw DdsError("could not create the DDS publisher/subscriber");
  }
  return self;
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string Participant::full_topic_name(const std::string& name) const {
  if (!name.empty() && name.front() == '/') return name.substr(1);
  return options_.topic_prefix + name;
}

fdds::Topic* Participant::topic(const std::string& name, const fdds::TypeSupport& type) {
  std::lock_guard lock(mutex_);
  const std::string full = full_topic_name(name);
  if (auto it = topics_.find(full); it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw DdsError("topic '" + full + "' is used with type " + it->second->get_type_name() +
                     " and " + type.get_type_name());
    }
    return it->second;
  }
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("could not register DDS type " + type.get_type_name());
    }
  }
  fdds::Topic* topic = participant_->create_topic(full, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("could not create DDS topic '" + full + "'");
  topics_.emplace(full, topic);
  return topic;
}

}  // namespace egomi::dds

namespace egomi::dds {

namespace {

[[noreturn]] void missing_profile(const char* kind, QosProfile profile, const std::string& file) {
  throw DdsError(std::string(kind) + " profile '" + std::string(profile_name(profile)) +
                 "' is not defined in " + file);
}

}  // namespace

fdds::DataWriterQos Participant::writer_qos(QosProfile profile,
                                            const EndpointOptions& options) const {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(std::string(profile_name(profile)), qos) !=
      ReturnCode_t::RETCODE_OK) {
    missing_profile("data_writer", profile, options_.profiles_file);
  }
  if (options.deadline_s > 0.0) qos.deadline().period = eprosima::fastrtps::Duration_t(options.deadline_s);
  return qos;
}

fdds::DataReaderQos Participant::reader_qos(QosProfile profile,
                                            const EndpointOptions& options) const {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(std::string(profile_name(profile)), qos) !=
      ReturnCode_t::RETCODE_OK) {
    missing_profile("data_reader", profile, options_.profiles_file);
  }
  if (options.deadline_s > 0.0) qos.deadline().period = eprosima::fastrtps::Duration_t(options.deadline_s);
  return qos;
}

}  // namespace egomi::dds
