// A client of openpi's websocket policy server (PROTOCOLS.md §1) on Boost.Beast.
//
// connect() opens ws://host:port/path, sends `Authorization: Api-Key <key>` when a key is
// set, and reads the metadata frame. infer() sends one binary request frame and waits for
// one reply, answering the server's pings meanwhile (Beast replies to control frames while
// a read is pending). Every wait is bounded: when a reply does not arrive within the
// receive timeout the socket is dropped, so a late reply can never be read as the answer
// to the next request. A text frame followed by close 1011 (openpi's error path) becomes a
// kServerError whose text is the server's traceback.
//
// After any error the client is disconnected; the caller reconnects (Backoff). Not
// thread-safe: one thread owns a client. wss:// uses TLS (OpenSSL through Asio) with the
// server's certificate verified against the system CAs or tls_ca_file, and its host name
// checked.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace egomi::gateway {

struct ServerUrl {
  std::string host;
  std::string port;
  std::string path = "/";
  bool secure = false;
};
// Parses ws://host[:port][/path] (port default 8000) or wss://. Throws std::invalid_argument.
ServerUrl parse_server_url(const std::string& url);

struct ClientOptions {
  std::string url = "ws://127.0.0.1:8000";
  std::string api_key;               // empty: no Authorization header
  double connect_timeout_s = 2.0;
  double receive_timeout_s = 2.0;
  std::string tls_ca_file;           // wss://: extra CA (PEM); empty: system CAs only
  bool tls_verify = true;            // wss://: verify the certificate and host name
};

enum class ClientErrorKind {
  kConnectFailed,   // TCP, upgrade or metadata failed
  kTimeout,         // no reply within receive_timeout_s; socket dropped
  kServerError,     // text frame and/or close 1011 from the server
  kClosed,          // the server closed or the connection broke
  kProtocol         // a frame of the wrong kind (e.g. text metadata)
};
const char* to_string(ClientErrorKind kind);

class ClientError : public std::runtime_error {
 public:
  ClientError(ClientErrorKind kind, const std::string& message)
      : std::runtime_error(message), kind_(kind) {}
  ClientErrorKind kind() const { return kind_; }

 private:
  ClientErrorKind kind_;
};

class OpenpiClient {
 public:
  explicit OpenpiClient(ClientOptions options);
  ~OpenpiClient();
  OpenpiClient(const OpenpiClient&) = delete;
  OpenpiClient& operator=(const OpenpiClient&) = delete;

  // Connects and reads the metadata frame (raw msgpack bytes). Throws ClientError.
  void connect();
  bool connected() const;
  // Sends `request` (one binary frame) and returns the reply's bytes. Throws ClientError;
  // on any error the connection is dropped first.
  std::vector<uint8_t> infer(const void* request, std::size_t size);
  // Drops the connection (a close frame is sent when the socket is healthy).
  void disconnect();
  const std::vector<uint8_t>& metadata() const { return metadata_; }

 private:
  struct Impl;
  ClientOptions options_;
  ServerUrl url_;
  std::unique_ptr<Impl> impl_;
  std::vector<uint8_t> metadata_;
};

}  // namespace egomi::gateway
