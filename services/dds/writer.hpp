// A typed DataWriter on a named QoS profile.
//
// Two ways to publish: write(sample) copies a caller-owned sample; loan() hands out a sample
// that lives in the writer's own memory (for plain types under data-sharing: zero-copy, the
// reader sees the very bytes written) and publish() sends it. loan() falls back to a heap
// sample where Fast DDS cannot loan, so callers use one code path for every type.
//
// Threading: one thread publishes at a time per Writer (Fast DDS writers are thread-safe,
// the loan bookkeeping here is not). write/publish never throw: they return false and count
// the failure, so a control loop can carry on.
#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastrtps/types/TypesBase.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "services/dds/dds_error.hpp"
#include "services/dds/msg_traits.hpp"
#include "services/dds/participant.hpp"
#include "services/dds/qos.hpp"

namespace egomi::dds {

template <class T>
class Writer {
 public:
  // A sample to fill in place. Discarded (not sent) unless handed to publish().
  class Loan {
   public:
    Loan(Loan&& other) noexcept { *this = std::move(other); }
    Loan& operator=(Loan&& other) noexcept {
      release();
      writer_ = other.writer_;
      sample_ = other.sample_;
      heap_ = std::move(other.heap_);
      other.writer_ = nullptr;
      other.sample_ = nullptr;
      return *this;
    }
    Loan(const Loan&) = delete;
    Loan& operator=(const Loan&) = delete;
    ~Loan() { release(); }

    T& operator*() { return *sample_; }
    T* operator->() { return sample_; }
    // True when the sample lives in DDS memory (zero-copy capable), false on the heap path.
    bool is_loaned() const { return heap_ == nullptr && sample_ != nullptr; }

   private:
    friend class Writer;
    Loan(eprosima::fastdds::dds::DataWriter* writer, T* sample, std::unique_ptr<T> heap)
        : writer_(writer), sample_(sample), heap_(std::move(heap)) {}
    void release() {
      if (writer_ != nullptr && sample_ != nullptr && heap_ == nullptr) {
        void* p = sample_;
        writer_->discard_loan(p);
      }
      writer_ = nullptr;
      sample_ = nullptr;
      heap_.reset();
    }
    eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
    T* sample_ = nullptr;
    std::unique_ptr<T> heap_;
  };

  Writer(std::shared_ptr<Participant> participant, const std::string& topic_name,
         QosProfile profile, const EndpointOptions& options = {})
      : participant_(std::move(participant)),
        type_(new typename PubSubTypeOf<T>::type()) {
    eprosima::fastdds::dds::Topic* topic = participant_->topic(topic_name, type_);
    writer_ = participant_->publisher()->create_datawriter(topic,
                                                           participant_->writer_qos(profile, options));
    if (writer_ == nullptr) {
      throw DdsError("could not create a writer on '" + participant_->full_topic_name(topic_name) +
                     "' with profile " + std::string(profile_name(profile)));
    }
  }

  ~Writer() {
    if (writer_ != nullptr) participant_->publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const T& sample) {
    const bool ok = writer_->write(const_cast<T*>(&sample));
    if (!ok) failures_.fetch_add(1, std::memory_order_relaxed);
    return ok;
  }

  Loan loan() {
    void* p = nullptr;
    if (writer_->loan_sample(p) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      return Loan(writer_, static_cast<T*>(p), nullptr);
    }
    auto heap = std::make_unique<T>();
    T* raw = heap.get();
    return Loan(writer_, raw, std::move(heap));
  }

  bool publish(Loan&& loan) {
    bool ok = writer_->write(loan.sample_);
    if (ok && loan.heap_ == nullptr) loan.sample_ = nullptr;  // DDS owns the loaned sample now
    if (!ok) failures_.fetch_add(1, std::memory_order_relaxed);
    loan.release();
    return ok;
  }

  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  // Polls the match count until at least `count` readers matched or timeout_s passed.
  bool wait_for_readers(int count, double timeout_s) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (matched_readers() < count) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  uint64_t failures() const { return failures_.load(std::memory_order_relaxed); }
  std::string topic_name() const { return writer_->get_topic()->get_name(); }
  eprosima::fastdds::dds::DataWriter* get() { return writer_; }

 private:
  std::shared_ptr<Participant> participant_;
  eprosima::fastdds::dds::TypeSupport type_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<uint64_t> failures_{0};
};

}  // namespace egomi::dds
