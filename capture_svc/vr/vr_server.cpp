// The VR page server: see vr_server.hpp. Everything below runs on the one I/O thread
// except start(), stop() and the port/session getters.
#include "capture_svc/vr/vr_server.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <optional>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include "capture_svc/vr/clock_offset_estimator.hpp"
#include "capture_svc/vr/static_files.hpp"
#include "services/core/clock.hpp"

namespace egomi::capture {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;
using PlainStream = beast::tcp_stream;
using TlsStream = beast::ssl_stream<beast::tcp_stream>;

namespace {

constexpr auto kHttpTimeout = std::chrono::seconds(30);
constexpr std::size_t kMaxOutbox = 64;        // queued server -> page messages per session
constexpr std::size_t kRecentPings = 8;       // pings a pong may answer
constexpr int64_t kMaxPongAge_ns = 10'000'000'000;

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

// A websocket session as the server sees it, whatever its transport.
class SessionBase {
 public:
  virtual ~SessionBase() = default;
  virtual void supersede() = 0;
};

}  // namespace

struct VrServer::Impl {
  Impl(VrServerOptions o, ErrorCounters& c, FrameHandler h)
      : options(std::move(o)), counters(c), on_frame(std::move(h)), files(options.web_dir) {}

  void listen(std::optional<tcp::acceptor>& acceptor, const std::string& host, uint16_t port,
              std::atomic<uint16_t>& bound);
  void accept(tcp::acceptor& acceptor, bool tls_listener);
  // A websocket session opened: it becomes the one that drives; returns its id.
  uint64_t activate(const std::shared_ptr<SessionBase>& session);
  bool is_active(const SessionBase* session) const { return active.lock().get() == session; }

  VrServerOptions options;
  ErrorCounters& counters;
  FrameHandler on_frame;
  StaticFiles files;
  asio::io_context ioc{1};
  std::optional<ssl::context> tls;
  std::optional<tcp::acceptor> http_acceptor;
  std::optional<tcp::acceptor> https_acceptor;
  std::atomic<uint16_t> http_port{0};
  std::atomic<uint16_t> https_port{0};
  std::atomic<uint64_t> session_count{0};
  std::weak_ptr<SessionBase> active;
  std::thread thread;
  bool started = false;
  bool stopped = false;
};

namespace {

template <class Stream>
constexpr bool kIsTls = std::is_same_v<Stream, TlsStream>;

// One websocket session on /ws.
template <class Stream>
class WsSession final : public SessionBase, public std::enable_shared_from_this<WsSession<Stream>> {
 public:
  WsSession(VrServer::Impl& server, Stream&& stream)
      : server_(server), ws_(std::move(stream)), ping_timer_(server.ioc), clock_(server.options.clock_window) {}

  void start(const http::request<http::string_body>& request) {
    websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(beast::role_type::server);
    t.idle_timeout = seconds(server_.options.idle_timeout_s);
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "egomi-vr"); }));
    ws_.read_message_max(server_.options.max_message_bytes);
    ws_.async_accept(request, [self = this->shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void supersede() override {
    if (closing_) return;
    closing_ = true;
    server_.counters.count("ws_superseded");
    spdlog::info("vr: session {} superseded by a newer page", id_);
    ping_timer_.cancel();
    if (writing_) {
      close_pending_ = true;
    } else {
      close();
    }
  }

 private:
  struct SentPing {
    uint32_t id = 0;
    int64_t t_host_ns = 0;   // 0: slot unused
  };
  struct Outgoing {
    bool ping = false;     // encoded with the time at which it is written
    std::string text;
  };

  void on_accept(beast::error_code ec) {
    if (ec) {
      server_.counters.count("ws_handshake_failed");
      spdlog::warn("vr: websocket upgrade failed: {}", ec.message());
      return;
    }
    id_ = server_.activate(this->shared_from_this());
    spdlog::info("vr: page connected (session {}, {})", id_, kIsTls<Stream> ? "wss" : "ws");
    send(Outgoing{true, {}});
    arm_ping();
    read();
  }

  void arm_ping() {
    ping_timer_.expires_after(seconds(server_.options.ping_period_s));
    ping_timer_.async_wait([self = this->shared_from_this()](beast::error_code ec) {
      if (ec || self->closing_) return;
      self->send(Outgoing{true, {}});
      self->arm_ping();
    });
  }

  void read() {
    ws_.async_read(buffer_, [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_read(ec);
    });
  }

  void on_read(beast::error_code ec) {
    const int64_t stamp_ns = realtime_ns();
    if (ec) {
      if (ec == websocket::error::message_too_big) {
        server_.counters.count("ws_oversize");
        spdlog::warn("vr: session {}: message above {} bytes, closed with 1009", id_, server_.options.max_message_bytes);
      } else if (ec != websocket::error::closed && ec != asio::error::operation_aborted) {
        spdlog::info("vr: session {} ended: {}", id_, ec.message());
      } else {
        spdlog::info("vr: session {} closed", id_);
      }
      closing_ = true;
      ping_timer_.cancel();
      return;
    }
    if (!ws_.got_text()) {
      reject("binary", "messages must be JSON text frames");
    } else {
      const auto data = buffer_.cdata();
      handle(std::string_view(static_cast<const char*>(data.data()), data.size()), stamp_ns);
    }
    buffer_.consume(buffer_.size());
    read();
  }

  void handle(std::string_view text, int64_t stamp_ns) {
    ParseResult r = parse_page_message(text);
    if (r.error != ParseError::kNone) {
      reject(to_string(r.error), r.detail);
      return;
    }
    if (auto* frame = std::get_if<PageFrame>(&*r.message)) {
      on_frame(*frame, stamp_ns);
    } else if (auto* pong = std::get_if<PagePong>(&*r.message)) {
      on_pong(*pong, stamp_ns);
    } else if (auto* info = std::get_if<PageInfo>(&*r.message)) {
      spdlog::info("vr: session {} {}: {}", id_, info->type, info->text);
    }
  }

  void on_frame(const PageFrame& frame, int64_t stamp_ns) {
    if (!server_.is_active(this)) {
      server_.counters.count("frame_superseded_session");
      return;
    }
    if (last_seq_ && frame.seq != *last_seq_ + 1) server_.counters.count("page_seq_gap");
    last_seq_ = frame.seq;
    FrameTiming timing;
    timing.stamp_ns = stamp_ns;
    timing.session = id_;
    timing.offset_measured = clock_.has_estimate();
    timing.clock_offset_ns = timing.offset_measured ? clock_.offset_ns()
                                                    : stamp_ns - std::llround(frame.t_sent_ms * 1e6);
    try {
      server_.on_frame(frame, timing);
    } catch (const std::exception& e) {
      server_.counters.count("frame_handler_failed");
      spdlog::error("vr: frame handler: {}", e.what());
    }
  }

  void on_pong(const PagePong& pong, int64_t stamp_ns) {
    const auto ping = std::find_if(recent_pings_.begin(), recent_pings_.end(),
                                   [&](const SentPing& p) { return p.t_host_ns != 0 && p.id == pong.id; });
    if (ping == recent_pings_.end() || stamp_ns - ping->t_host_ns > kMaxPongAge_ns ||
        !clock_.add(ping->t_host_ns, pong.t_page_ms, stamp_ns)) {
      server_.counters.count("bad_pong");
      return;
    }
    if (clock_.size() == 1) {
      spdlog::info("vr: session {} clock offset {:.3f} ms (rtt {:.3f} ms)", id_, static_cast<double>(clock_.offset_ns()) * 1e-6,
                   static_cast<double>(clock_.rtt_ns()) * 1e-6);
    }
  }

  // A rejected message: counted as page_<reason>, answered with an error (the first one
  // of a session logged as a warning, the rest at debug).
  void reject(std::string_view reason, const std::string& detail) {
    server_.counters.count("page_" + std::string(reason));
    if (rejected_++ == 0) {
      spdlog::warn("vr: session {}: rejected a message ({}): {}", id_, reason, detail);
    } else {
      spdlog::debug("vr: session {}: rejected a message ({}): {}", id_, reason, detail);
    }
    send(Outgoing{false, encode_error(reason, detail)});
  }

  void send(Outgoing message) {
    if (closing_) return;
    if (outbox_.size() >= kMaxOutbox) {
      server_.counters.count("ws_outbox_full");
      return;
    }
    outbox_.push_back(std::move(message));
    if (!writing_) write_next();
  }

  void write_next() {
    Outgoing& next = outbox_.front();
    if (next.ping) {
      const SentPing sent{next_ping_id_++, realtime_ns()};
      next.text = encode_ping(sent.id, sent.t_host_ns);
      recent_pings_[sent.id % kRecentPings] = sent;
    }
    writing_ = true;
    ws_.text(true);
    ws_.async_write(asio::buffer(next.text), [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_write(ec);
    });
  }

  void on_write(beast::error_code ec) {
    writing_ = false;
    outbox_.pop_front();
    if (ec) {
      closing_ = true;
      ping_timer_.cancel();
      return;
    }
    if (close_pending_) {
      close_pending_ = false;
      close();
    } else if (!outbox_.empty() && !closing_) {
      write_next();
    }
  }

  void close() {
    outbox_.clear();
    ws_.async_close(websocket::close_reason(websocket::close_code::policy_error, "superseded by a newer page"),
                    [self = this->shared_from_this()](beast::error_code) {});
  }

  VrServer::Impl& server_;
  websocket::stream<Stream> ws_;
  beast::flat_buffer buffer_;
  asio::steady_timer ping_timer_;
  ClockOffsetEstimator clock_;
  std::deque<Outgoing> outbox_;
  std::array<SentPing, kRecentPings> recent_pings_{};
  uint32_t next_ping_id_ = 1;
  std::optional<uint64_t> last_seq_;
  uint64_t id_ = 0;
  uint64_t rejected_ = 0;
  bool writing_ = false;
  bool closing_ = false;
  bool close_pending_ = false;
};

// One HTTP connection: static files, /healthz, or the upgrade to a websocket on /ws.
template <class Stream>
class HttpSession final : public std::enable_shared_from_this<HttpSession<Stream>> {
 public:
  template <class... Args>
  HttpSession(VrServer::Impl& server, Args&&... args) : server_(server), stream_(std::forward<Args>(args)...) {}

  void start() {
    beast::get_lowest_layer(stream_).expires_after(kHttpTimeout);
    if constexpr (kIsTls<Stream>) {
      stream_.async_handshake(ssl::stream_base::server, [self = this->shared_from_this()](beast::error_code ec) {
        if (ec) {
          // Typically the headset's browser not (yet) accepting the self-signed certificate.
          self->server_.counters.count("tls_handshake_failed");
          spdlog::debug("vr: TLS handshake failed: {}", ec.message());
          return;
        }
        self->read();
      });
    } else {
      read();
    }
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(8192);
    parser_->body_limit(1024);
    beast::get_lowest_layer(stream_).expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, *parser_, [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_read(ec);
    });
  }

  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream) {
      shutdown();
      return;
    }
    if (ec) {
      if (ec != beast::error::timeout && ec != asio::error::operation_aborted) {
        server_.counters.count("http_bad_request");
        spdlog::debug("vr: bad HTTP request: {}", ec.message());
      }
      return;
    }
    http::request<http::string_body> req = parser_->release();
    if (websocket::is_upgrade(req)) {
      const std::string target(req.target());
      if (target.substr(0, target.find('?')) == "/ws") {
        beast::get_lowest_layer(stream_).expires_never();
        std::make_shared<WsSession<Stream>>(server_, std::move(stream_))->start(req);
        return;
      }
      respond(req, http::status::not_found, "text/plain; charset=utf-8", "the websocket is at /ws\n");
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      server_.counters.count("http_bad_method");
      respond(req, http::status::method_not_allowed, "text/plain; charset=utf-8", "GET or HEAD only\n");
      return;
    }
    const std::string target(req.target());
    if (target == "/healthz") {
      respond(req, http::status::ok, "text/plain; charset=utf-8", "OK\n");
      return;
    }
    const auto file = server_.files.resolve(target);
    std::optional<std::string> body;
    if (file) body = server_.files.read(*file);
    if (!body) {
      server_.counters.count("http_not_found");
      respond(req, http::status::not_found, "text/plain; charset=utf-8", "not found\n");
      return;
    }
    respond(req, http::status::ok, StaticFiles::content_type(*file), std::move(*body));
  }

  void respond(const http::request<http::string_body>& req, http::status status, std::string_view type,
               std::string body) {
    response_ = http::response<http::string_body>(status, req.version());
    response_.set(http::field::server, "egomi-vr");
    response_.set(http::field::content_type, beast::string_view(type.data(), type.size()));
    response_.set(http::field::cache_control, "no-store");
    response_.keep_alive(req.keep_alive());
    const std::size_t size = body.size();
    if (req.method() != http::verb::head) response_.body() = std::move(body);
    response_.prepare_payload();
    if (req.method() == http::verb::head) response_.content_length(size);
    http::async_write(stream_, response_, [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;
      if (self->response_.keep_alive()) {
        self->read();
      } else {
        self->shutdown();
      }
    });
  }

  void shutdown() {
    if constexpr (kIsTls<Stream>) {
      stream_.async_shutdown([self = this->shared_from_this()](beast::error_code) {});
    } else {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    }
  }

  VrServer::Impl& server_;
  Stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  http::response<http::string_body> response_;
};

}  // namespace

void VrServer::Impl::listen(std::optional<tcp::acceptor>& acceptor, const std::string& host, uint16_t port,
                            std::atomic<uint16_t>& bound) {
  beast::error_code ec;
  const auto address = asio::ip::make_address(host, ec);
  if (ec) throw std::runtime_error("vr server: bad listen address '" + host + "': " + ec.message());
  const tcp::endpoint endpoint(address, port);
  const std::string where = host + ":" + std::to_string(port);
  acceptor.emplace(ioc);
  if (acceptor->open(endpoint.protocol(), ec)) throw std::runtime_error("vr server: socket for " + where + ": " + ec.message());
  acceptor->set_option(asio::socket_base::reuse_address(true), ec);
  if (acceptor->bind(endpoint, ec)) throw std::runtime_error("vr server: bind " + where + ": " + ec.message());
  if (acceptor->listen(asio::socket_base::max_listen_connections, ec)) {
    throw std::runtime_error("vr server: listen " + where + ": " + ec.message());
  }
  bound = acceptor->local_endpoint().port();
}

void VrServer::Impl::accept(tcp::acceptor& acceptor, bool tls_listener) {
  acceptor.async_accept([this, &acceptor, tls_listener](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || !acceptor.is_open()) return;
    if (ec) {
      // EMFILE and friends: count, wait a little, go on accepting.
      counters.count("accept_failed");
      auto timer = std::make_shared<asio::steady_timer>(ioc, std::chrono::milliseconds(100));
      timer->async_wait([this, &acceptor, tls_listener, timer](beast::error_code) { accept(acceptor, tls_listener); });
      return;
    }
    beast::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    if (tls_listener) {
      std::make_shared<HttpSession<TlsStream>>(*this, std::move(socket), *tls)->start();
    } else {
      std::make_shared<HttpSession<PlainStream>>(*this, std::move(socket))->start();
    }
    accept(acceptor, tls_listener);
  });
}

uint64_t VrServer::Impl::activate(const std::shared_ptr<SessionBase>& session) {
  const std::shared_ptr<SessionBase> previous = active.lock();
  active = session;
  if (previous) previous->supersede();
  counters.count("ws_sessions");
  return session_count.fetch_add(1) + 1;
}

VrServer::VrServer(VrServerOptions options, ErrorCounters& counters, FrameHandler on_frame)
    : impl_(std::make_unique<Impl>(std::move(options), counters, std::move(on_frame))) {}

VrServer::~VrServer() { stop(); }

void VrServer::start() {
  Impl& s = *impl_;
  if (s.started) return;
  if (s.options.https_enabled) {
    s.tls.emplace(ssl::context::tls_server);
    s.tls->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 | ssl::context::no_sslv3 |
                       ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1);
    beast::error_code ec;
    s.tls->use_certificate_chain_file(s.options.cert_file.string(), ec);
    if (ec) throw std::runtime_error("vr server: certificate " + s.options.cert_file.string() + ": " + ec.message());
    s.tls->use_private_key_file(s.options.key_file.string(), ssl::context::pem, ec);
    if (ec) throw std::runtime_error("vr server: key " + s.options.key_file.string() + ": " + ec.message());
    s.listen(s.https_acceptor, s.options.https_host, s.options.https_port, s.https_port);
    s.accept(*s.https_acceptor, true);
  }
  if (s.options.http_enabled) {
    s.listen(s.http_acceptor, "127.0.0.1", s.options.http_port, s.http_port);
    s.accept(*s.http_acceptor, false);
  }
  s.started = true;
  s.thread = std::thread([&s] {
    for (;;) {
      try {
        s.ioc.run();
        return;
      } catch (const std::exception& e) {
        // A handler that throws must not end the server: count it and keep serving.
        s.counters.count("io_handler_failed");
        spdlog::error("vr: I/O handler failed: {}", e.what());
      }
    }
  });
}

void VrServer::stop() {
  Impl& s = *impl_;
  if (!s.started || s.stopped) return;
  s.stopped = true;
  asio::post(s.ioc, [&s] {
    beast::error_code ignored;
    if (s.http_acceptor) s.http_acceptor->close(ignored);
    if (s.https_acceptor) s.https_acceptor->close(ignored);
    s.ioc.stop();
  });
  s.thread.join();
}

uint16_t VrServer::http_port() const { return impl_->http_port.load(); }
uint16_t VrServer::https_port() const { return impl_->https_port.load(); }
uint64_t VrServer::sessions() const { return impl_->session_count.load(); }

}  // namespace egomi::capture
