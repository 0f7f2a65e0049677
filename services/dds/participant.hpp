// One Fast DDS DomainParticipant of a process, created from the XML profiles, with one
// publisher, one subscriber and the process's topics. Writers and readers share ownership
// of it, so it is deleted (and its /dev/shm segments with it) after the last of them.
//
// Threading: topic() and register_type() may be called from any thread.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "services/dds/qos.hpp"

namespace egomi::dds {

struct ParticipantOptions {
  std::string name = "egomi";                        // participant name seen by tools
  uint32_t domain_id = 0;
  std::string profiles_file;                          // XML file; empty: default_profiles_file()
  std::string participant_profile = "egomi.localhost";
  std::string topic_prefix = "egomi/";                // prepended to relative topic names
};

// The profiles file installed next to the executables: <exe dir>/../share/egomi/dds/
// egomi_profiles.xml (the build tree has the same layout), or $EGOMI_DDS_PROFILES when set.
std::string default_profiles_file();

class Participant {
 public:
  // Loads the profiles and creates the participant. Throws DdsError naming the file or the
  // profile that failed.
  static std::shared_ptr<Participant> create(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic of that relative name ("state/ee"), created on first use; a name starting with
  // '/' is absolute and gets no prefix. Throws DdsError on a type clash.
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       const eprosima::fastdds::dds::TypeSupport& type);

  std::string full_topic_name(const std::string& name) const;

  // The QoS of a named profile with the endpoint options applied. Throws DdsError when the
  // profiles file does not define it.
  eprosima::fastdds::dds::DataWriterQos writer_qos(QosProfile profile,
                                                   const EndpointOptions& options) const;
  eprosima::fastdds::dds::DataReaderQos reader_qos(QosProfile profile,
                                                   const EndpointOptions& options) const;

  eprosima::fastdds::dds::DomainParticipant* get() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  const ParticipantOptions& options() const { return options_; }

 private:
  explicit Participant(ParticipantOptions options);

  class Events;  // logs remote participants discovered, dropped, refused

  ParticipantOptions options_;
  std::unique_ptr<Events> events_;  // outlives participant_ (deleted in ~Participant)
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace egomi::dds
