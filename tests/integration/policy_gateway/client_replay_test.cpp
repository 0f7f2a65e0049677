// The openpi client against the replay server over loopback, as real processes: metadata,
// /healthz, a valid chunk, every malformed reply rejected with its own reason, the
// traceback + close 1011 path, a receive timeout that drops the socket so a late reply is
// never taken for the next one, reconnect after the server is killed and restarted,
// policy-check, and an openpi-style Python client (msgpack_numpy wire rules).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "policy_gateway/backoff.hpp"
#include "policy_gateway/episode.hpp"
#include "policy_gateway/openpi_client.hpp"
#include "policy_gateway/openpi_protocol.hpp"
#include "services/core/clock.hpp"
#include "services/math/relative.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::gateway {
namespace {

using testing::Process;
using testing::project_binary;
using testing::wait_until;

ClientOptions client_options(const std::string& url, double connect_timeout_s, double receive_timeout_s) {
  ClientOptions o;
  o.url = url;
  o.connect_timeout_s = connect_timeout_s;
  o.receive_timeout_s = receive_timeout_s;
  return o;
}

// A replay server child on a free port (or a given one).
struct Server {
  std::unique_ptr<Process> process;
  std::string port;

  explicit Server(std::vector<std::string> args, const std::string& fixed_port = "0") {
    args.insert(args.begin(), {"--port", fixed_port, "--log-level", "warn"});
    process = std::make_unique<Process>(project_binary("egomi_replay_server"), args);
    EXPECT_TRUE(process->wait_for_output("listening on ws://127.0.0.1:", 10.0)) << process->stderr_text();
    const std::string out = process->stdout_text();
    const std::size_t colon = out.rfind(':');
    port = out.substr(colon + 1, out.find('\n', colon) - colon - 1);
  }
  std::string url() const { return "ws://127.0.0.1:" + port; }
};

// An observation holding `state_rel` as <f4 and one small image.
msgpack::sbuffer observation(const math::EeVector& state_rel) {
  static std::vector<float> s;
  s.assign(state_rel.data(), state_rel.data() + state_rel.size());
  static const std::vector<uint8_t> image(3 * 8 * 8, 7);
  ObservationView obs;
  obs.state = {DType::kFloat32, {29}, reinterpret_cast<const uint8_t*>(s.data()), 4 * s.size()};
  obs.images.push_back({"cam_high", {DType::kUint8, {3, 8, 8}, image.data(), image.size()}});
  obs.prompt = "pick up the cup";
  msgpack::sbuffer b;
  encode_observation(ObservationKeys{}, obs, b);
  return b;
}

math::EeVector demo_state(std::size_t frame) {
  const Episode e = Episode::synthetic();
  return math::to_relative_input(e.frame(frame), e.layout());
}

DecodedResponse infer(OpenpiClient& client, const msgpack::sbuffer& request) {
  const std::vector<uint8_t> reply = client.infer(request.data(), request.size());
  return decode_response(reply.data(), reply.size(), 40, 29);
}

TEST(GatewayClientTest, MetadataHealthzAndAValidChunk) {
  Server server({"--latency-ms", "5", "--jitter-ms", "0", "--mode", "nearest"});
  OpenpiClient client(client_options(server.url(), 2.0, 2.0));
  client.connect();
  const auto meta = msgpack_to_json(client.metadata().data(), client.metadata().size());
  ASSERT_TRUE(meta.has_value());
  EXPECT_NE(meta->find("\"rot6d_layout\": \"columns\""), std::string::npos) << *meta;
  const DecodedResponse r = infer(client, observation(demo_state(30)));
  ASSERT_EQ(r.error, ResponseError::kNone) << r.detail;
  const math::EeChunk expected = Episode::synthetic().chunk_at(30, 40);
  EXPECT_LT((r.actions - expected).cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_TRUE(r.policy_infer_ms.has_value());

  // GET /healthz answers 200 OK without an upgrade.
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(std::stoi(server.port)));
  inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0) << std::strerror(errno);
  const std::string get = "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n";
  ASSERT_EQ(write(fd, get.data(), get.size()), static_cast<ssize_t>(get.size()));
  char buf[256] = {};
  const ssize_t n = read(fd, buf, sizeof(buf) - 1);
  close(fd);
  ASSERT_GT(n, 0);
  EXPECT_EQ(std::string(buf).rfind("HTTP/1.1 200 OK", 0), 0U) << buf;
}

TEST(GatewayClientTest, EachMalformedReplyHasItsOwnReason) {
  const std::pair<const char*, ResponseError> cases[] = {
      {"nan", ResponseError::kNonFinite},         {"wrong_shape", ResponseError::kWrongShape},
      {"wrong_dtype", ResponseError::kWrongDtype}, {"truncated", ResponseError::kTruncated},
      {"string_keys", ResponseError::kStringKeys}};
  for (const auto& [fault, reason] : cases) {
    SCOPED_TRACE(fault);
    Server server({"--latency-ms", "0", "--jitter-ms", "0", "--fault", fault, "--fault-after", "1"});
    OpenpiClient client(client_options(server.url(), 2.0, 2.0));
    client.connect();
    EXPECT_EQ(infer(client, observation(demo_state(0))).error, ResponseError::kNone);
    EXPECT_EQ(infer(client, observation(demo_state(0))).error, reason);
    EXPECT_TRUE(client.connected());  // a bad chunk is rejected; the connection stays
  }
}

TEST(GatewayClientTest, TracebackAndClose1011BecomeAServerError) {
  Server server({"--latency-ms", "0", "--fault", "error_1011"});
  OpenpiClient client(client_options(server.url(), 2.0, 2.0));
  client.connect();
  try {
    (void)infer(client, observation(demo_state(0)));
    FAIL() << "no error";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.kind(), ClientErrorKind::kServerError);
    EXPECT_NE(std::string(e.what()).find("close code 1011"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Traceback"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(client.connected());
  client.connect();  // the server keeps accepting
  EXPECT_TRUE(client.connected());
}

TEST(GatewayClientTest, TimeoutDropsTheSocketSoALateReplyIsNeverTakenForTheNext) {
  Server server({"--mode", "nearest", "--latency-ms", "0", "--jitter-ms", "0", "--slow-first", "1",
                 "--slow-ms", "1500"});
  OpenpiClient client(client_options(server.url(), 2.0, 0.3));
  client.connect();
  const int64_t t0 = monotonic_ns();
  try {
    (void)infer(client, observation(demo_state(100)));
    FAIL() << "no timeout";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.kind(), ClientErrorKind::kTimeout) << e.what();
  }
  EXPECT_LT(ns_to_s(monotonic_ns() - t0), 1.0);
  EXPECT_FALSE(client.connected());
  // The server serializes inference, so requests time out until the slow one is done;
  // each attempt reconnects, and whatever is answered must be for frame 300.
  DecodedResponse r;
  r.error = ResponseError::kMalformed;
  EXPECT_TRUE(wait_until([&] {
    try {
      client.connect();
      r = infer(client, observation(demo_state(300)));
      return true;
    } catch (const ClientError&) {
      return false;
    }
  }, 10.0));
  ASSERT_EQ(r.error, ResponseError::kNone);
  // The answer is frame 300's chunk, not the late frame-100 reply.
  EXPECT_LT((r.actions - Episode::synthetic().chunk_at(300, 40)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(GatewayClientTest, ReconnectsAfterTheServerIsKilledAndRestarted) {
  auto server = std::make_unique<Server>(std::vector<std::string>{"--latency-ms", "0"});
  const std::string port = server->port;
  OpenpiClient client(client_options(server->url(), 0.5, 1.0));
  client.connect();
  EXPECT_EQ(infer(client, observation(demo_state(0))).error, ResponseError::kNone);
  server->process->kill();
  server.reset();
  EXPECT_THROW((void)infer(client, observation(demo_state(0))), ClientError);
  EXPECT_THROW(client.connect(), ClientError);
  server = std::make_unique<Server>(std::vector<std::string>{"--latency-ms", "0"}, port);
  Backoff backoff(0.01, 0.2);
  bool ok = wait_until([&] {
    try {
      client.connect();
      return infer(client, observation(demo_state(0))).error == ResponseError::kNone;
    } catch (const ClientError&) {
      return false;
    }
  }, 10.0, backoff.next_s());
  EXPECT_TRUE(ok);
}

TEST(GatewayClientTest, BackoffIsExponentialAndCapped) {
  Backoff b(0.1, 0.5);
  EXPECT_DOUBLE_EQ(b.next_s(), 0.1);
  EXPECT_DOUBLE_EQ(b.next_s(), 0.2);
  EXPECT_DOUBLE_EQ(b.next_s(), 0.4);
  EXPECT_DOUBLE_EQ(b.next_s(), 0.5);
  b.reset();
  EXPECT_DOUBLE_EQ(b.next_s(), 0.1);
}

TEST(GatewayClientTest, PolicyCheckJsonAndErrors) {
  Server server({"--latency-ms", "0"});
  Process ok(project_binary("egomi_policy_check"), {"--server", server.url(), "--n", "5", "--json"});
  ASSERT_EQ(ok.wait_exit(20.0), 0) << ok.stderr_text();
  const std::string out = ok.stdout_text();
  EXPECT_NE(out.find("\"action_shape\":[40,29]"), std::string::npos) << out;
  EXPECT_NE(out.find("\"action_dtype\":\"<f4\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"rtt_ms\":{\"p50\""), std::string::npos) << out;
  Server bad({"--latency-ms", "0", "--fault", "nan"});
  Process fail(project_binary("egomi_policy_check"), {"--server", bad.url(), "--n", "3"});
  EXPECT_EQ(fail.wait_exit(20.0), 1);
  EXPECT_NE(fail.stderr_text().find("non_finite"), std::string::npos) << fail.stderr_text();
}

TEST(GatewayClientTest, AnswersPingsWhileWaitingForASlowInference) {
  // The server pings every 0.1 s, drops a peer silent for 0.3 s, and infers for 1.0 s.
  Process server("/usr/bin/python3", {EGOMI_PY_PING_SERVER, "30"});
  ASSERT_TRUE(server.wait_for_output("listening on ws://127.0.0.1:", 10.0)) << server.stderr_text();
  const std::string out = server.stdout_text();
  const std::size_t colon = out.rfind(':');
  const std::string url = "ws://127.0.0.1:" + out.substr(colon + 1, out.find('\n', colon) - colon - 1);
  OpenpiClient client(client_options(url, 2.0, 3.0));
  client.connect();
  for (int i = 0; i < 2; ++i) {
    const DecodedResponse r = infer(client, observation(demo_state(0)));
    EXPECT_EQ(r.error, ResponseError::kNone) << r.detail;
  }
  EXPECT_TRUE(client.connected());
}

TEST(GatewayClientTest, WssVerifiesTheServerCertificate) {
  const std::string dir = ::testing::TempDir();
  const std::string cert = dir + "/egomi-gw-" + std::to_string(getpid()) + ".crt";
  const std::string key = dir + "/egomi-gw-" + std::to_string(getpid()) + ".key";
  Process openssl("/usr/bin/openssl", {"req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", key,
                                       "-out", cert, "-days", "1", "-subj", "/CN=127.0.0.1",
                                       "-addext", "subjectAltName=IP:127.0.0.1"});
  ASSERT_EQ(openssl.wait_exit(30.0), 0) << openssl.stderr_text();
  Process server("/usr/bin/python3", {EGOMI_PY_PING_SERVER, "30", cert, key});
  ASSERT_TRUE(server.wait_for_output("listening on wss://127.0.0.1:", 10.0)) << server.stderr_text();
  const std::string out = server.stdout_text();
  const std::size_t colon = out.rfind(':');
  const std::string url = "wss://127.0.0.1:" + out.substr(colon + 1, out.find('\n', colon) - colon - 1);
  ClientOptions trusted = client_options(url, 2.0, 3.0);
  trusted.tls_ca_file = cert;
  OpenpiClient client(trusted);
  client.connect();
  EXPECT_EQ(infer(client, observation(demo_state(0))).error, ResponseError::kNone);
  OpenpiClient untrusted(client_options(url, 2.0, 3.0));
  try {
    untrusted.connect();
    FAIL() << "a self-signed certificate was accepted without its CA";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.kind(), ClientErrorKind::kConnectFailed);
    EXPECT_NE(std::string(e.what()).find("TLS handshake"), std::string::npos) << e.what();
  }
  std::remove(cert.c_str());
  std::remove(key.c_str());
}

TEST(GatewayClientTest, OpenpiStylePythonClientTalksToTheReplayServer) {
  Server server({"--latency-ms", "0"});
  Process py("/usr/bin/python3", {EGOMI_PY_CLIENT, server.url(), "3"});
  ASSERT_EQ(py.wait_exit(30.0), 0) << py.stdout_text() << py.stderr_text();
  EXPECT_NE(py.stdout_text().find("actions (40, 29) float32"), std::string::npos) << py.stdout_text();
}

}  // namespace
}  // namespace egomi::gateway
