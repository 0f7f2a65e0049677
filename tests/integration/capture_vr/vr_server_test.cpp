// VrServer in-process against a Boost.Beast client on loopback: static files over HTTP and
// HTTPS (the self-signed certificate), refusals (404, 405), a plain-text client on the TLS
// port; the websocket: ping first, pong -> measured clock offset, frames handed over with
// their stamps, bad JSON and binary messages answered with an error while the session goes
// on, an oversized message closed with 1009, a newer page superseding the older with 1008.
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "capture_svc/vr/self_signed_certificate.hpp"
#include "capture_svc/vr/vr_server.hpp"
#include "services/core/clock.hpp"

namespace egomi::capture {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;

const char* kFrame = R"({"type":"frame","seq":SEQ,"t_display_ms":1000.5,"t_sent_ms":990.25,"space":"local",
  "head":{"tracked":true,"p":[0,1.6,0],"q":[0,0,0,1]},"left":null,"right":null})";

std::string frame_text(int seq) {
  std::string s = kFrame;
  s.replace(s.find("SEQ"), 3, std::to_string(seq));
  return s;
}

bool wait_for(const std::function<bool()>& condition, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

uint64_t count_of(const ErrorCounters& c, const std::string& reason) {
  for (const auto& [r, n] : c.snapshot()) {
    if (r == reason) return n;
  }
  return 0;
}

class VrServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("egomi-vr-server-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_ / "web");
    std::ofstream(dir_ / "web/index.html") << "<html>egomi</html>";
    std::ofstream(dir_ / "web/vr.js") << "export {};";
    const auto cert = SelfSignedCertificate::load_or_create(dir_ / "state", SelfSignedCertificate::host_names());
    VrServerOptions o;
    o.https_host = "127.0.0.1";
    o.https_port = 0;
    o.http_port = 0;
    o.cert_file = cert.cert_file();
    o.key_file = cert.key_file();
    o.web_dir = dir_ / "web";
    o.max_message_bytes = 4096;
    o.ping_period_s = 0.05;
    server_ = std::make_unique<VrServer>(o, counters_, [this](const PageFrame& f, const FrameTiming& t) {
      const std::lock_guard lock(mutex_);
      frames_.emplace_back(f, t);
    });
    server_->start();
    ASSERT_NE(server_->http_port(), 0);
    ASSERT_NE(server_->https_port(), 0);
  }
  void TearDown() override {
    server_->stop();
    server_.reset();
    std::filesystem::remove_all(dir_);
  }

  http::response<http::string_body> get(const std::string& target, http::verb verb = http::verb::get) {
    asio::io_context ioc;
    beast::tcp_stream stream(ioc);
    stream.expires_after(std::chrono::seconds(5));
    stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server_->http_port()));
    http::request<http::string_body> req(verb, target, 11);
    req.set(http::field::host, "127.0.0.1");
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.skip(verb == http::verb::head);  // a HEAD response has Content-Length but no body
    http::read(stream, buffer, parser);
    return parser.release();
  }

  std::size_t frames() {
    const std::lock_guard lock(mutex_);
    return frames_.size();
  }

  std::filesystem::path dir_;
  ErrorCounters counters_;
  std::unique_ptr<VrServer> server_;
  std::mutex mutex_;
  std::vector<std::pair<PageFrame, FrameTiming>> frames_;
};

// A websocket client on the plain port; every read is bounded (5 s).
class Page {
 public:
  explicit Page(uint16_t port) : ws_(ioc_) {
    beast::get_lowest_layer(ws_).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    ws_.handshake("127.0.0.1", "/ws");
  }
  // The next text message as JSON.
  nlohmann::json read() {
    beast::flat_buffer buffer;
    const beast::error_code ec = read(buffer);
    if (ec) throw std::runtime_error("page read: " + ec.message());
    return nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
  }
  // The next message that is not a ping.
  nlohmann::json read_non_ping() {
    for (;;) {
      nlohmann::json j = read();
      if (j["type"] != "ping") return j;
    }
  }
  void send(const std::string& text, bool binary = false) {
    ws_.binary(binary);
    ws_.write(asio::buffer(text));
  }
  // Reads until the server closes; returns the close code (-1: another error or timeout).
  int read_until_closed() {
    beast::flat_buffer buffer;
    beast::error_code ec;
    for (int i = 0; i < 1000 && !ec; ++i) {
      ec = read(buffer);
      buffer.consume(buffer.size());
    }
    return ec == websocket::error::closed ? static_cast<int>(ws_.reason().code) : -1;
  }

 private:
  beast::error_code read(beast::flat_buffer& buffer) {
    beast::error_code result;
    bool done = false;
    ws_.async_read(buffer, [&](beast::error_code ec, std::size_t) {
      result = ec;
      done = true;
    });
    ioc_.restart();
    ioc_.run_for(std::chrono::seconds(5));
    if (done) return result;
    beast::get_lowest_layer(ws_).close();  // the pending read completes, aborted
    ioc_.restart();
    ioc_.run();
    return asio::error::timed_out;
  }

 private:
  asio::io_context ioc_;
  websocket::stream<beast::tcp_stream> ws_;
};

TEST_F(VrServerTest, ServesThePageAndRefusesTheRest) {
  auto res = get("/");
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(res.body(), "<html>egomi</html>");
  EXPECT_EQ(res[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_EQ(res[http::field::cache_control], "no-store");
  res = get("/vr.js?x=1");
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(res[http::field::content_type], "text/javascript; charset=utf-8");
  EXPECT_EQ(get("/healthz").body(), "OK\n");
  EXPECT_EQ(get("/missing.js").result(), http::status::not_found);
  EXPECT_EQ(get("/../web/index.html").result(), http::status::not_found);
  EXPECT_EQ(get("/", http::verb::post).result(), http::status::method_not_allowed);
  res = get("/", http::verb::head);
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(res[http::field::content_length], "18");
  EXPECT_EQ(res.body(), "");
  EXPECT_EQ(count_of(counters_, "http_not_found"), 2U);
  EXPECT_EQ(count_of(counters_, "http_bad_method"), 1U);
}

TEST_F(VrServerTest, ServesThePageOverTlsAndCountsAFailedHandshake) {
  asio::io_context ioc;
  ssl::context ctx(ssl::context::tls_client);
  ctx.set_verify_mode(ssl::verify_none);  // self-signed: the browser asks the operator instead
  beast::ssl_stream<beast::tcp_stream> stream(ioc, ctx);
  beast::get_lowest_layer(stream).expires_after(std::chrono::seconds(5));
  beast::get_lowest_layer(stream).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server_->https_port()));
  stream.handshake(ssl::stream_base::client);
  http::request<http::string_body> req(http::verb::get, "/", 11);
  req.set(http::field::host, "127.0.0.1");
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  EXPECT_EQ(res.result(), http::status::ok);
  EXPECT_EQ(res.body(), "<html>egomi</html>");

  // Plain HTTP on the TLS port: the handshake fails, is counted, the server goes on.
  beast::tcp_stream plain(ioc);
  plain.expires_after(std::chrono::seconds(5));
  plain.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server_->https_port()));
  http::write(plain, req);
  beast::error_code ec;
  http::response<http::string_body> junk;
  http::read(plain, buffer, junk, ec);
  EXPECT_TRUE(ec);
  EXPECT_TRUE(wait_for([&] { return count_of(counters_, "tls_handshake_failed") == 1; }, 5.0));
  EXPECT_EQ(get("/").result(), http::status::ok);
}

TEST_F(VrServerTest, PingPongGivesAMeasuredOffsetAndFramesArriveStamped) {
  Page page(server_->http_port());
  const nlohmann::json ping = page.read();
  ASSERT_EQ(ping["type"], "ping");
  const int64_t t_host_ns = ping["t_host_ns"].get<int64_t>();
  EXPECT_NEAR(static_cast<double>(realtime_ns() - t_host_ns), 0.0, 1e9);
  // The page clock is 1000 s behind the host clock here.
  const double t_page_ms = static_cast<double>(realtime_ns()) * 1e-6 - 1e6;
  // An unknown id is not ours: rejected; the ping's own id is accepted.
  page.send(nlohmann::json{{"type", "pong"}, {"id", 999}, {"t_page_ms", t_page_ms}}.dump());
  page.send(nlohmann::json{{"type", "pong"}, {"id", ping["id"]}, {"t_page_ms", t_page_ms}}.dump());
  page.send(R"({"type":"hello","user_agent":"test"})");
  const int64_t before_ns = realtime_ns();
  page.send(frame_text(0));
  page.send(frame_text(1));
  ASSERT_TRUE(wait_for([&] { return frames() == 2; }, 5.0));
  const std::lock_guard lock(mutex_);
  const auto& [f, t] = frames_[1];
  EXPECT_EQ(f.seq, 1U);
  EXPECT_TRUE(t.offset_measured);
  EXPECT_EQ(t.session, 1U);
  EXPECT_NEAR(static_cast<double>(t.clock_offset_ns), 1e12, 0.5e9);
  EXPECT_GE(t.stamp_ns, before_ns);
  EXPECT_LE(t.stamp_ns, realtime_ns());
  EXPECT_EQ(count_of(counters_, "page_seq_gap"), 0U);
  EXPECT_EQ(count_of(counters_, "bad_pong"), 1U);
}

TEST_F(VrServerTest, BeforeAnyPongTheOffsetComesFromTheSendTime) {
  Page page(server_->http_port());
  page.send(frame_text(0));
  ASSERT_TRUE(wait_for([&] { return frames() == 1; }, 5.0));
  const std::lock_guard lock(mutex_);
  const auto& t = frames_[0].second;
  EXPECT_FALSE(t.offset_measured);
  EXPECT_EQ(t.clock_offset_ns, t.stamp_ns - 990'250'000);
}

TEST_F(VrServerTest, BadMessagesAreAnsweredCountedAndTheSessionGoesOn) {
  Page page(server_->http_port());
  page.send("{not json");
  nlohmann::json e = page.read_non_ping();
  EXPECT_EQ(e["type"], "error");
  EXPECT_EQ(e["reason"], "bad_json");
  page.send(R"({"type":"frame","seq":0})");
  e = page.read_non_ping();
  EXPECT_EQ(e["reason"], "missing_field");
  page.send("\x01\x02", true);
  e = page.read_non_ping();
  EXPECT_EQ(e["reason"], "binary");
  page.send(frame_text(5));
  page.send(frame_text(7));
  ASSERT_TRUE(wait_for([&] { return frames() == 2; }, 5.0));
  EXPECT_EQ(count_of(counters_, "page_bad_json"), 1U);
  EXPECT_EQ(count_of(counters_, "page_missing_field"), 1U);
  EXPECT_EQ(count_of(counters_, "page_binary"), 1U);
  EXPECT_EQ(count_of(counters_, "page_seq_gap"), 1U);
}

TEST_F(VrServerTest, AnOversizedMessageClosesWith1009) {
  Page page(server_->http_port());
  page.send(std::string(5000, ' ') + "{}");
  EXPECT_EQ(page.read_until_closed(), 1009);
  EXPECT_TRUE(wait_for([&] { return count_of(counters_, "ws_oversize") == 1; }, 5.0));
  // The server keeps serving: a new page connects and streams.
  Page again(server_->http_port());
  again.send(frame_text(0));
  EXPECT_TRUE(wait_for([&] { return frames() == 1; }, 5.0));
}

TEST_F(VrServerTest, ANewerPageSupersedesTheOlder) {
  Page first(server_->http_port());
  first.send(frame_text(0));
  ASSERT_TRUE(wait_for([&] { return frames() == 1; }, 5.0));
  Page second(server_->http_port());
  EXPECT_EQ(first.read_until_closed(), 1008);
  second.send(frame_text(0));
  ASSERT_TRUE(wait_for([&] { return frames() == 2; }, 5.0));
  EXPECT_EQ(server_->sessions(), 2U);
  EXPECT_EQ(count_of(counters_, "ws_superseded"), 1U);
  const std::lock_guard lock(mutex_);
  EXPECT_EQ(frames_[1].second.session, 2U);
}

}  // namespace
}  // namespace egomi::capture
