// A typed DataReader on a named QoS profile that hands every valid sample to a callback.
//
// Samples are taken as loans: for plain types under data-sharing the callback reads the
// writer's memory directly (zero-copy); otherwise Fast DDS deserialises into its own pool.
// A zero-copy sample may be overwritten by the writer once its history wraps: after the
// callback the reader checks the sample and counts `overwritten` when it was, so a consumer
// that must not see torn data copies it out first and checks overwritten() (images are
// best effort; state topics are not zero-copy).
//
// Threading: callbacks run on a Fast DDS listener thread, one at a time per reader, and
// must not block. Before the first sample arrives nothing is called. The destructor
// detaches the listener before deleting the reader.
#pragma once

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastrtps/types/TypesBase.h>

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "services/dds/dds_error.hpp"
#include "services/dds/msg_traits.hpp"
#include "services/dds/participant.hpp"
#include "services/dds/qos.hpp"

namespace egomi::dds {

struct SampleMeta {
  int64_t source_timestamp_ns = 0;     // writer's write() time (CLOCK_REALTIME)
  int64_t reception_timestamp_ns = 0;  // reader's reception time (CLOCK_REALTIME)
};

struct ReaderCallbacks {
  // A writer missed the reader's deadline; argument: total misses so far.
  std::function<void(uint64_t)> on_deadline_missed;
  // The number of matched writers changed; argument: current count.
  std::function<void(int)> on_matched;
};

template <class T>
class Reader {
 public:
  using Callback = std::function<void(const T&, const SampleMeta&)>;

  Reader(std::shared_ptr<Participant> participant, const std::string& topic_name,
         QosProfile profile, Callback on_sample, const EndpointOptions& options = {},
         ReaderCallbacks callbacks = {})
      : participant_(std::move(participant)),
        type_(new typename PubSubTypeOf<T>::type()),
        listener_(this),
        on_sample_(std::move(on_sample)),
        callbacks_(std::move(callbacks)) {
    namespace fdds = eprosima::fastdds::dds;
    fdds::Topic* topic = participant_->topic(topic_name, type_);
    reader_ = participant_->subscriber()->create_datareader(
        topic, participant_->reader_qos(profile, options), &listener_, fdds::StatusMask::all());
    if (reader_ == nullptr) {
      throw DdsError("could not create a reader on '" + participant_->full_topic_name(topic_name) +
                     "' with profile " + std::string(profile_name(profile)));
    }
  }

  ~Reader() {
    if (reader_ == nullptr) return;
    reader_->set_listener(nullptr, eprosima::fastdds::dds::StatusMask::none());
    participant_->subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  uint64_t received() const { return received_.load(); }
  uint64_t deadline_missed() const { return deadline_missed_.load(); }
  uint64_t overwritten() const { return overwritten_.load(); }
  uint64_t callback_errors() const { return callback_errors_.load(); }
  int matched_writers() const { return matched_.load(); }

  bool wait_for_writers(int count, double timeout_s) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (matched_writers() < count) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

 private:
  class Listener final : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(Reader* owner) : owner_(owner) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      owner_->drain(reader);
    }
    void on_requested_deadline_missed(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override {
      owner_->deadline_missed_.store(static_cast<uint64_t>(status.total_count));
      if (owner_->callbacks_.on_deadline_missed) {
        owner_->callbacks_.on_deadline_missed(static_cast<uint64_t>(status.total_count));
      }
    }
    void on_subscription_matched(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
      owner_->matched_.store(status.current_count);
      if (owner_->callbacks_.on_matched) owner_->callbacks_.on_matched(status.current_count);
    }

   private:
    Reader* owner_;
  };

  void drain(eprosima::fastdds::dds::DataReader* reader) {
    using eprosima::fastrtps::types::ReturnCode_t;
    eprosima::fastdds::dds::LoanableSequence<T> data;
    eprosima::fastdds::dds::SampleInfoSeq infos;
    while (reader->take(data, infos) == ReturnCode_t::RETCODE_OK) {
      for (eprosima::fastdds::dds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
        if (!infos[i].valid_data) continue;
        SampleMeta meta;
        meta.source_timestamp_ns = infos[i].source_timestamp.to_ns();
        meta.reception_timestamp_ns = infos[i].reception_timestamp.to_ns();
        received_.fetch_add(1);
        try {
          on_sample_(data[i], meta);
        } catch (const std::exception& e) {
          // A consumer's bug must not take the listener thread (and the process) down.
          callback_errors_.fetch_add(1);
          spdlog::error("reader callback on '{}' threw: {}", reader->get_topicdescription()->get_name(),
                        e.what());
        }
        if (!reader->is_sample_valid(&data[i], &infos[i])) overwritten_.fetch_add(1);
      }
      reader->return_loan(data, infos);
    }
  }

  std::shared_ptr<Participant> participant_;
  eprosima::fastdds::dds::TypeSupport type_;
  Listener listener_;
  Callback on_sample_;
  ReaderCallbacks callbacks_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<uint64_t> received_{0};
  std::atomic<uint64_t> deadline_missed_{0};
  std::atomic<uint64_t> overwritten_{0};
  std::atomic<uint64_t> callback_errors_{0};
  std::atomic<int> matched_{0};
};

}  // namespace egomi::dds
