// The error thrown when DDS set-up fails (profiles, participant, topic, endpoint creation).
// Runtime write/take failures are not exceptions: they are counted on the health topic.
#pragma once

#include <stdexcept>
#include <string>

namespace egomi::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace egomi::dds
