// ControlSocket: the recorder service's local control endpoint, a Unix stream socket that
// `egomi_record` talks to. One request line per connection ("start [prompt]", "stop",
// "status"), answered with one JSON line (docs/raw_episode.md, "Starting and stopping").
//
// At construction a socket file left by a dead service is removed; one that still answers
// means another recorder is running, and construction fails. The destructor stops the
// thread and removes the file.
//
// Threading: its own thread calls handler, one request at a time; a handler that throws
// is answered with {"ok": false, "error": ...}. A client that sends nothing for 1 s is
// dropped.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <thread>

namespace egomi::recorder {

class ControlSocket {
 public:
  using Handler = std::function<std::string(const std::string& request)>;

  // Binds and listens on path. Throws RecorderError with errno text.
  ControlSocket(std::string path, Handler handler);
  ~ControlSocket();
  ControlSocket(const ControlSocket&) = delete;
  ControlSocket& operator=(const ControlSocket&) = delete;

  const std::string& path() const { return path_; }

 private:
  void run() noexcept;
  void serve(int client);

  const std::string path_;
  Handler handler_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The client side: sends one request line to the socket at path and returns the reply
// line (without its newline). Throws RecorderError (errno text) when the service cannot be
// reached or does not answer within timeout_s.
std::string control_request(const std::string& path, const std::string& request, double timeout_s);

}  // namespace egomi::recorder
