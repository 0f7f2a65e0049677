// The error the recorder throws from its control calls (EpisodeRecorder::start, the
// episode folder operations): a failed system call, with the path and errno text. Worker
// threads never throw; they record the failure in the recorder's status instead.
#pragma once

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace egomi::recorder {

class RecorderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "what 'path': strerror(err)": the message of every failed system call.
inline std::string errno_message(const std::string& what, const std::string& path, int err) {
  return what + " '" + path + "': " + std::strerror(err);
}

}  // namespace egomi::recorder
