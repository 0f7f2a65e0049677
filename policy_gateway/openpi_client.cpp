// Boost.Beast websocket client of the openpi policy server: see openpi_client.hpp.
#include "policy_gateway/openpi_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>

#include <algorithm>
#include <chrono>
#include <optional>

namespace egomi::gateway {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;
using PlainWs = websocket::stream<beast::tcp_stream>;
using TlsWs = websocket::stream<beast::ssl_stream<beast::tcp_stream>>;

ServerUrl parse_server_url(const std::string& url) {
  ServerUrl out;
  std::string rest;
  if (url.rfind("ws://", 0) == 0) {
    rest = url.substr(5);
  } else if (url.rfind("wss://", 0) == 0) {
    rest = url.substr(6);
    out.secure = true;
  } else {
    throw std::invalid_argument("server url '" + url + "' must start with ws:// or wss://");
  }
  const std::size_t slash = rest.find('/');
  std::string authority = rest.substr(0, slash);
  if (slash != std::string::npos) out.path = rest.substr(slash);
  const std::size_t colon = authority.rfind(':');
  if (colon != std::string::npos) {
    out.host = authority.substr(0, colon);
    out.port = authority.substr(colon + 1);
  } else {
    out.host = authority;
    out.port = out.secure ? "443" : "8000";
  }
  if (out.host.empty() || out.port.empty() ||
      !std::all_of(out.port.begin(), out.port.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw std::invalid_argument("server url '" + url + "' has no valid host:port");
  }
  return out;
}

const char* to_string(ClientErrorKind kind) {
  switch (kind) {
    case ClientErrorKind::kConnectFailed: return "connect_failed";
    case ClientErrorKind::kTimeout: return "receive_timeout";
    case ClientErrorKind::kServerError: return "server_error";
    case ClientErrorKind::kClosed: return "connection_closed";
    case ClientErrorKind::kProtocol: return "protocol_error";
  }
  return "unknown";
}

struct OpenpiClient::Impl {
  asio::io_context ioc;
  ssl::context tls{ssl::context::tls_client};
  std::optional<PlainWs> plain;
  std::optional<TlsWs> secure;
  beast::flat_buffer buffer;

  bool open() const { return (plain && plain->is_open()) || (secure && secure->is_open()); }
  bool exists() const { return plain.has_value() || secure.has_value(); }
  // Calls f with whichever websocket stream exists.
  template <class F>
  void with(F&& f) {
    if (secure) f(*secure);
    else if (plain) f(*plain);
  }
  void close_socket() {
    with([](auto& ws) {
      beast::error_code ignored;
      beast::get_lowest_layer(ws).socket().close(ignored);
    });
  }
  void reset() {
    close_socket();
    plain.reset();
    secure.reset();
  }

  // Runs the io_context until `done` or the timeout; on timeout closes the socket (the
  // pending operation then completes with operation_aborted) and returns false.
  bool run_until(const bool& done, double timeout_s) {
    ioc.restart();
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(timeout_s));
    while (!done && std::chrono::steady_clock::now() < deadline) {
      ioc.run_one_until(deadline);
      if (ioc.stopped()) ioc.restart();
    }
    if (done) return true;
    close_socket();
    ioc.restart();
    while (!done) ioc.run_one();
    return false;
  }

  // Reads one message into `buffer` within timeout_s; returns the error code.
  beast::error_code read(double timeout_s, bool& timed_out) {
    bool done = false;
    beast::error_code result;
    buffer.clear();
    with([&](auto& ws) {
      ws.async_read(buffer, [&](beast::error_code ec, std::size_t) {
        result = ec;
        done = true;
      });
    });
    timed_out = !run_until(done, timeout_s);
    return result;
  }

  bool got_text() {
    bool text = false;
    with([&](auto& ws) { text = ws.got_text(); });
    return text;
  }
  websocket::close_reason reason() {
    websocket::close_reason r;
    with([&](auto& ws) { r = ws.reason(); });
    return r;
  }
};

OpenpiClient::OpenpiClient(ClientOptions options)
    : options_(std::move(options)), url_(parse_server_url(options_.url)),
      impl_(std::make_unique<Impl>()) {
  if (url_.secure) {
    auto& tls = impl_->tls;
    tls.set_default_verify_paths();
    if (!options_.tls_ca_file.empty()) tls.load_verify_file(options_.tls_ca_file);
    tls.set_verify_mode(options_.tls_verify ? ssl::verify_peer : ssl::verify_none);
  }
}

OpenpiClient::~OpenpiClient() { disconnect(); }

bool OpenpiClient::connected() const { return impl_->open(); }

void OpenpiClient::disconnect() {
  if (!impl_->exists()) return;
  if (impl_->open()) {
    bool done = false;
    impl_->with([&](auto& ws) {
      ws.async_close(websocket::close_code::normal, [&](beast::error_code) { done = true; });
    });
    impl_->run_until(done, 0.2);
  }
  impl_->reset();
}

void OpenpiClient::connect() {
  disconnect();
  Impl& im = *impl_;
  if (url_.secure) im.secure.emplace(im.ioc, im.tls);
  else im.plain.emplace(im.ioc);
  const auto fail = [&](const std::string& what) {
    im.reset();
    throw ClientError(ClientErrorKind::kConnectFailed, "connect to " + options_.url + ": " + what);
  };
  beast::error_code ec;
  tcp::resolver resolver(im.ioc);
  const auto endpoints = resolver.resolve(url_.host, url_.port, ec);
  if (ec) fail("resolve: " + ec.message());
  bool done = false;
  im.with([&](auto& ws) {
    beast::get_lowest_layer(ws).async_connect(
        endpoints, [&](beast::error_code e, const tcp::endpoint&) { ec = e; done = true; });
  });
  if (!im.run_until(done, options_.connect_timeout_s)) fail("tcp connect timed out");
  if (ec) fail("tcp connect: " + ec.message());
  im.with([](auto& ws) { beast::get_lowest_layer(ws).socket().set_option(tcp::no_delay(true)); });
  if (im.secure) {
    auto& stream = im.secure->next_layer();
    // SSL_set_tlsext_host_name, without its C cast.
    if (SSL_ctrl(stream.native_handle(), SSL_CTRL_SET_TLSEXT_HOSTNAME, TLSEXT_NAMETYPE_host_name,
                 const_cast<char*>(url_.host.c_str())) != 1) {
      fail("TLS SNI");
    }
    if (options_.tls_verify) stream.set_verify_callback(ssl::host_name_verification(url_.host));
    done = false;
    stream.async_handshake(ssl::stream_base::client, [&](beast::error_code e) { ec = e; done = true; });
    if (!im.run_until(done, options_.connect_timeout_s)) fail("TLS handshake timed out");
    if (ec) fail("TLS handshake: " + ec.message());
  }
  const std::string key = options_.api_key;
  done = false;
  im.with([&](auto& ws) {
    ws.set_option(websocket::stream_base::decorator([key](websocket::request_type& req) {
      req.set(beast::http::field::user_agent, "egomi-policy-gateway");
      if (!key.empty()) req.set(beast::http::field::authorization, "Api-Key " + key);
    }));
    ws.read_message_max(0);
    ws.auto_fragment(false);
    ws.write_buffer_bytes(1 << 20);  // masking buffer: one send per request, not 4 KiB ones
    ws.async_handshake(url_.host + ":" + url_.port, url_.path,
                       [&](beast::error_code e) { ec = e; done = true; });
  });
  if (!im.run_until(done, options_.connect_timeout_s)) fail("websocket upgrade timed out");
  if (ec) fail("websocket upgrade: " + ec.message());
  bool timed_out = false;
  ec = im.read(options_.connect_timeout_s, timed_out);
  if (timed_out) fail("no metadata frame within " + std::to_string(options_.connect_timeout_s) + " s");
  if (ec) fail("metadata frame: " + ec.message());
  if (im.got_text()) fail("metadata frame is text, expected binary msgpack");
  const auto bytes = im.buffer.data();
  const auto* p = static_cast<const uint8_t*>(bytes.data());
  metadata_.assign(p, p + bytes.size());
  im.with([](auto& ws) { ws.binary(true); });
}

std::vector<uint8_t> OpenpiClient::infer(const void* request, std::size_t size) {
  if (!connected()) throw ClientError(ClientErrorKind::kClosed, "not connected");
  Impl& im = *impl_;
  const auto drop = [&](ClientErrorKind kind, const std::string& what) {
    im.reset();
    throw ClientError(kind, what);
  };
  beast::error_code ec;
  bool done = false;
  im.with([&](auto& ws) {
    ws.async_write(asio::buffer(request, size),
                   [&](beast::error_code e, std::size_t) { ec = e; done = true; });
  });
  if (!im.run_until(done, options_.receive_timeout_s)) drop(ClientErrorKind::kTimeout, "send timed out");
  if (ec) drop(ClientErrorKind::kClosed, "send: " + ec.message());
  bool timed_out = false;
  ec = im.read(options_.receive_timeout_s, timed_out);
  if (timed_out) {
    drop(ClientErrorKind::kTimeout,
         "no reply within " + std::to_string(options_.receive_timeout_s) + " s; socket dropped");
  }
  if (ec == websocket::error::closed) {
    const auto reason = im.reason();
    drop(reason.code == websocket::close_code::internal_error ? ClientErrorKind::kServerError
                                                              : ClientErrorKind::kClosed,
         "server closed the connection with code " + std::to_string(reason.code) + " " +
             std::string(reason.reason.c_str()));
  }
  if (ec) drop(ClientErrorKind::kClosed, "receive: " + ec.message());
  if (im.got_text()) {
    const std::string traceback = beast::buffers_to_string(im.buffer.data());
    ec = im.read(std::min(options_.receive_timeout_s, 1.0), timed_out);
    std::string close_text = "no close frame followed";
    if (!timed_out && ec == websocket::error::closed) {
      close_text = "close code " + std::to_string(im.reason().code);
    }
    drop(ClientErrorKind::kServerError,
         "server error (" + close_text + "), traceback:\n" + traceback);
  }
  const auto bytes = im.buffer.data();
  const auto* p = static_cast<const uint8_t*>(bytes.data());
  return std::vector<uint8_t>(p, p + bytes.size());
}

}  // namespace egomi::gateway
