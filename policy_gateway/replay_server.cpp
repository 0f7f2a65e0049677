// The replay policy server: see replay_server.hpp.
#include "policy_gateway/replay_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <msgpack.hpp>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "policy_gateway/ndarray.hpp"
#include "policy_gateway/openpi_protocol.hpp"
#include "services/core/clock.hpp"

namespace egomi::gateway {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Packer = msgpack::packer<msgpack::sbuffer>;

void pack_str(Packer& pk, std::string_view s) {
  pk.pack_str(static_cast<uint32_t>(s.size()));
  pk.pack_str_body(s.data(), static_cast<uint32_t>(s.size()));
}

// The request's state as a 29-D vector; throws std::runtime_error (sent as traceback).
math::EeVector request_state(const std::string_view request, const std::string& key) {
  std::size_t offset = 0;
  // Bin and str objects reference the request bytes instead of being copied (the images
  // are most of a request).
  const auto reference_all = [](msgpack::type::object_type, std::size_t, void*) { return true; };
  const msgpack::object_handle h = msgpack::unpack(request.data(), request.size(), offset,
                                                   reference_all, nullptr,
                                                   network_unpack_limit(request.size()));
  const msgpack::object& root = h.get();
  if (root.type != msgpack::type::MAP) throw std::runtime_error("request is not a map");
  for (uint32_t i = 0; i < root.via.map.size; ++i) {
    const auto& kv = root.via.map.ptr[i];
    if (kv.key.type != msgpack::type::STR ||
        std::string_view(kv.key.via.str.ptr, kv.key.via.str.size) != key) {
      continue;
    }
    NdArrayRef a;
    const NdArrayError e = parse_ndarray(kv.val, a);
    if (e != NdArrayError::kNone) {
      throw std::runtime_error("state '" + key + "': " + std::string(to_string(e)));
    }
    const std::size_t n = a.size_bytes / dtype_size(a.dtype);
    if (n != static_cast<std::size_t>(math::kEeDim) || a.dtype == DType::kUint8) {
      throw std::runtime_error("state '" + key + "' must hold 29 floats");
    }
    math::EeVector v;
    for (int j = 0; j < math::kEeDim; ++j) {
      if (a.dtype == DType::kFloat32) {
        float f;
        std::memcpy(&f, a.data + 4 * j, 4);
        v[j] = f;
      } else {
        std::memcpy(&v[j], a.data + 8 * j, 8);
      }
    }
    return v;
  }
  throw std::runtime_error("KeyError: '" + key + "' not in request");
}

}  // namespace

ReplayFault parse_replay_fault(const std::string& text) {
  if (text == "none") return ReplayFault::kNone;
  if (text == "nan") return ReplayFault::kNan;
  if (text == "wrong_shape") return ReplayFault::kWrongShape;
  if (text == "wrong_dtype") return ReplayFault::kWrongDtype;
  if (text == "truncated") return ReplayFault::kTruncated;
  if (text == "string_keys") return ReplayFault::kStringKeys;
  if (text == "error_1011") return ReplayFault::kError1011;
  throw std::invalid_argument("unknown fault '" + text +
                              "' (none, nan, wrong_shape, wrong_dtype, truncated, string_keys, "
                              "error_1011)");
}

ReplayServer::ReplayServer(ReplayOptions options, Episode episode)
    : options_(std::move(options)), episode_(std::move(episode)), rng_state_(options_.seed * 2654435761ULL + 1) {}

uint16_t ReplayServer::listen() {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(options_.port);
  if (::inet_pton(AF_INET, options_.host.c_str(), &addr.sin_addr) != 1) {
    throw std::runtime_error("bad IPv4 host '" + options_.host + "'");
  }
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    throw std::runtime_error("bind " + options_.host + ":" + std::to_string(options_.port) +
                             ": " + std::strerror(errno));
  }
  if (::listen(listen_fd_, 16) != 0) throw std::runtime_error(std::string("listen: ") + std::strerror(errno));
  socklen_t len = sizeof(addr);
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  return ntohs(addr.sin_port);
}

void ReplayServer::run(const std::function<bool()>& stop_requested) {
  while (!stop_requested()) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    const std::lock_guard lock(sessions_mutex_);
    open_fds_.insert(fd);
    threads_.emplace_back([this, fd] { session(fd); });
  }
  {
    const std::lock_guard lock(sessions_mutex_);
    for (const int fd : open_fds_) ::shutdown(fd, SHUT_RDWR);
  }
  for (std::thread& t : threads_) t.join();
  ::close(listen_fd_);
}

std::string ReplayServer::reply_for(std::string_view request, int64_t t_ns) {
  const std::lock_guard lock(inference_mutex_);
  const int64_t start_ns = monotonic_ns();
  const uint64_t n = requests_.fetch_add(1);
  if (observer_) observer_(request);
  const math::EeVector state = request_state(request, options_.state_key);
  if (first_request_ns_ == 0) first_request_ns_ = t_ns;
  std::size_t frame = 0;
  if (options_.mode == ReplayMode::kNearest) {
    frame = episode_.nearest_frame(state);
  } else {
    const double t_s = static_cast<double>(t_ns - first_request_ns_) * 1e-9;
    frame = static_cast<std::size_t>(std::floor(t_s * episode_.fps())) % episode_.size();
  }
  const bool faulty = options_.fault != ReplayFault::kNone && n >= options_.fault_after;
  if (faulty && options_.fault == ReplayFault::kError1011) {
    throw std::runtime_error("RuntimeError: injected failure for request " + std::to_string(n));
  }
  double wait_ms = options_.latency_ms;
  if (n < options_.slow_first) {
    wait_ms = options_.slow_ms;
  } else if (options_.jitter_ms > 0.0) {
    rng_state_ = rng_state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(rng_state_ >> 11) / static_cast<double>(1ULL << 53);
    wait_ms += (2.0 * u - 1.0) * options_.jitter_ms;
  }
  math::EeChunk chunk = episode_.chunk_at(frame, options_.horizon);
  if (faulty && options_.fault == ReplayFault::kNan) chunk(3, 5) = std::numeric_limits<double>::quiet_NaN();
  const int rows = faulty && options_.fault == ReplayFault::kWrongShape ? options_.horizon - 1
                                                                        : options_.horizon;
  std::vector<uint8_t> bytes;
  DType dtype = options_.float64 ? DType::kFloat64 : DType::kFloat32;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < math::kEeDim; ++c) {
      const double v = chunk(r, c);
      const std::size_t at = bytes.size();
      if (dtype == DType::kFloat64) {
        bytes.resize(at + 8);
        std::memcpy(bytes.data() + at, &v, 8);
      } else {
        const float f = static_cast<float>(v);
        bytes.resize(at + 4);
        std::memcpy(bytes.data() + at, &f, 4);
      }
    }
  }
  const double elapsed_ms = static_cast<double>(monotonic_ns() - start_ns) * 1e-6;
  if (wait_ms > elapsed_ms) {
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(wait_ms - elapsed_ms));
  }
  const double infer_ms = static_cast<double>(monotonic_ns() - start_ns) * 1e-6;
  msgpack::sbuffer out;
  Packer pk(&out);
  pk.pack_map(3);
  pack_str(pk, "actions");
  if (faulty && options_.fault == ReplayFault::kStringKeys) {
    pk.pack_map(4);
    pack_str(pk, "__ndarray__");
    pk.pack_true();
    pack_str(pk, "data");
    pk.pack_bin(static_cast<uint32_t>(bytes.size()));
    pk.pack_bin_body(reinterpret_cast<const char*>(bytes.data()), static_cast<uint32_t>(bytes.size()));
    pack_str(pk, "dtype");
    pack_str(pk, dtype_str(dtype));
    pack_str(pk, "shape");
    pk.pack_array(2);
    pk.pack(rows);
    pk.pack(math::kEeDim);
  } else {
    NdArrayView view{dtype, {rows, math::kEeDim}, bytes.data(), bytes.size()};
    if (faulty && options_.fault == ReplayFault::kWrongDtype) {
      // The same bytes labelled as raw uint8 (a server returning the wrong dtype).
      view.dtype = DType::kUint8;
      view.shape = {rows, math::kEeDim, static_cast<int64_t>(dtype_size(dtype))};
    }
    pack_ndarray(pk, view);
  }
  pack_str(pk, "policy_timing");
  pk.pack_map(1);
  pack_str(pk, "infer_ms");
  pk.pack(infer_ms);
  pack_str(pk, "server_timing");
  pk.pack_map(prev_total_ms_ < 0.0 ? 1 : 2);
  pack_str(pk, "infer_ms");
  pk.pack(infer_ms);
  if (prev_total_ms_ >= 0.0) {
    pack_str(pk, "prev_total_ms");
    pk.pack(prev_total_ms_);
  }
  prev_total_ms_ = static_cast<double>(monotonic_ns() - start_ns) * 1e-6;
  std::string reply(out.data(), out.size());
  if (faulty && options_.fault == ReplayFault::kTruncated) reply.resize(reply.size() - 10);
  return reply;
}

void ReplayServer::session(int fd) {
  asio::io_context ioc;
  try {
    tcp::socket socket(ioc);
    socket.assign(tcp::v4(), fd);
    socket.set_option(tcp::no_delay(true));
    beast::flat_buffer buffer;
    http::request<http::string_body> req;
    http::read(socket, buffer, req);
    if (!websocket::is_upgrade(req)) {
      http::response<http::string_body> res;
      res.version(req.version());
      if (req.target() == "/healthz") {
        res.result(http::status::ok);
        res.body() = "OK\n";
      } else {
        res.result(http::status::upgrade_required);
        res.body() = "websocket upgrade required\n";
      }
      res.prepare_payload();
      http::write(socket, res);
      beast::error_code ignored;
      socket.shutdown(tcp::socket::shutdown_both, ignored);
    } else {
      websocket::stream<tcp::socket> ws(std::move(socket));
      ws.read_message_max(0);
      ws.accept(req);
      ws.binary(true);
      msgpack::sbuffer meta;
      Packer pk(&meta);
      pk.pack_map(5);
      pack_str(pk, "server");
      pack_str(pk, "egomi_replay");
      pack_str(pk, "mode");
      pack_str(pk, options_.mode == ReplayMode::kReplay ? "replay" : "nearest");
      pack_str(pk, "action_horizon");
      pk.pack(options_.horizon);
      pack_str(pk, "action_dim");
      pk.pack(math::kEeDim);
      pack_str(pk, "rot6d_layout");
      pack_str(pk, math::to_string(episode_.layout()));
      ws.write(asio::buffer(meta.data(), meta.size()));
      for (;;) {
        beast::flat_buffer in;
        ws.read(in);
        const auto bytes = in.cdata();
        const std::string_view request(static_cast<const char*>(bytes.data()), bytes.size());
        std::string reply;
        try {
          reply = reply_for(request, realtime_ns());
        } catch (const std::exception& e) {
          const std::string tb = std::string("Traceback (most recent call last):\n  egomi replay server\n") + e.what();
          spdlog::warn("request failed, closing with 1011: {}", e.what());
          ws.text(true);
          ws.write(asio::buffer(tb));
          ws.close(websocket::close_code::internal_error);
          break;
        }
        ws.binary(true);
        ws.write(asio::buffer(reply));
      }
    }
  } catch (const std::exception& e) {
    spdlog::debug("connection ended: {}", e.what());
  }
  const std::lock_guard lock(sessions_mutex_);
  open_fds_.erase(fd);
}

}  // namespace egomi::gateway
