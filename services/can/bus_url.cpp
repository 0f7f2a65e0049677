// URL parsing and opening of a CanBus (bus_url.hpp).
#include "services/can/bus_url.hpp"

#include <arpa/inet.h>
#include <net/if.h>

#include <charconv>
#include <set>
#include <vector>

#include "services/can/socketcan_bus.hpp"
#include "services/can/udp_bus.hpp"

namespace egomi::can {

namespace {

[[noreturn]] void bad(std::string_view url, std::string_view part, std::string_view expected) {
  throw BusUrlError("bad CAN bus URL \"" + std::string(url) + "\": " + std::string(part) +
                    ": expected " + std::string(expected));
}

bool parse_int(std::string_view text, long min, long max, long* out) {
  long value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || value < min || value > max) {
    return false;
  }
  *out = value;
  return true;
}

bool parse_bool(std::string_view url, std::string_view key, std::string_view value) {
  if (value == "true" || value == "1") return true;
  if (value == "false" || value == "0") return false;
  bad(url, std::string(key) + "=\"" + std::string(value) + "\"", "true or false");
}

struct Query {
  std::string_view key;
  std::string_view value;
};

std::vector<Query> parse_query(std::string_view url, std::string_view query,
                               const std::set<std::string_view>& accepted,
                               std::string_view accepted_text) {
  std::vector<Query> out;
  std::set<std::string_view> seen;
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view item = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
    const std::size_t eq = item.find('=');
    if (item.empty() || eq == std::string_view::npos || eq == 0) {
      bad(url, "query item \"" + std::string(item) + "\"", "key=value");
    }
    const std::string_view key = item.substr(0, eq);
    if (accepted.count(key) == 0) {
      bad(url, "option \"" + std::string(key) + "\"", accepted_text);
    }
    if (!seen.insert(key).second) {
      bad(url, "option \"" + std::string(key) + "\" given twice", "each option at most once");
    }
    out.push_back({key, item.substr(eq + 1)});
  }
  return out;
}

}  // namespace

BusUrlParts parse_bus_url(std::string_view url) {
  BusUrlParts parts;
  const std::size_t colon = url.find(':');
  if (colon == std::string_view::npos) {
    bad(url, "no transport", "\"socketcan:IFACE\" or \"udp:[GROUP[:PORT]]\"");
  }
  const std::string_view scheme = url.substr(0, colon);
  std::string_view rest = url.substr(colon + 1);
  std::string_view query;
  if (const std::size_t q = rest.find('?'); q != std::string_view::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
    if (query.empty()) {
      bad(url, "empty query after '?'", "options like fd=true");
    }
  }

  if (scheme == "socketcan") {
    parts.transport = BusUrlParts::Transport::kSocketCan;
    if (rest.empty()) {
      bad(url, "missing interface", "socketcan:IFACE, e.g. socketcan:can0");
    }
    if (rest.size() >= IFNAMSIZ || rest.find_first_of("/: \t") != std::string_view::npos) {
      bad(url, "interface \"" + std::string(rest) + "\"",
          "a network interface name of at most " + std::to_string(IFNAMSIZ - 1) +
              " characters without '/', ':' or spaces");
    }
    parts.interface = std::string(rest);
    for (const Query& q : parse_query(url, query, {"fd"}, "fd (the only socketcan option)")) {
      parts.fd = parse_bool(url, q.key, q.value);
    }
    return parts;
  }

  if (scheme == "udp") {
    parts.transport = BusUrlParts::Transport::kUdp;
    if (rest.find('[') != std::string_view::npos || rest.find(':') != rest.rfind(':')) {
      bad(url, "group \"" + std::string(rest) + "\"",
          "an IPv4 multicast group (IPv6 is not supported: it does not loop back over lo)");
    }
    if (!rest.empty()) {
      std::string_view group = rest;
      if (const std::size_t c = rest.find(':'); c != std::string_view::npos) {
        group = rest.substr(0, c);
        const std::string_view port_text = rest.substr(c + 1);
        long port = 0;
        if (!parse_int(port_text, 1, 65535, &port)) {
          bad(url, "port \"" + std::string(port_text) + "\"", "a port number 1..65535");
        }
        parts.port = static_cast<uint16_t>(port);
      }
      in_addr addr{};
      const std::string group_text(group);
      if (::inet_pton(AF_INET, group_text.c_str(), &addr) != 1 ||
          !IN_MULTICAST(ntohl(addr.s_addr))) {
        bad(url, "group \"" + group_text + "\"",
            "an IPv4 multicast address in 224.0.0.0/4, e.g. 239.74.163.2");
      }
      parts.group = group_text;
    }
    for (const Query& q :
         parse_query(url, query, {"iface", "ttl", "fd"}, "one of iface, ttl, fd")) {
      if (q.key == "fd") {
        parts.fd = parse_bool(url, q.key, q.value);
      } else if (q.key == "ttl") {
        long ttl = 0;
        if (!parse_int(q.value, 0, 255, &ttl)) {
          bad(url, "ttl=\"" + std::string(q.value) + "\"", "a multicast TTL 0..255");
        }
        parts.ttl = static_cast<int>(ttl);
      } else {
        in_addr addr{};
        const std::string iface(q.value);
        if (::inet_pton(AF_INET, iface.c_str(), &addr) != 1 || addr.s_addr == htonl(INADDR_ANY) ||
            IN_MULTICAST(ntohl(addr.s_addr))) {
          bad(url, "iface=\"" + iface + "\"",
              "a local unicast IPv4 address such as 127.0.0.1 (not 0.0.0.0)");
        }
        parts.iface = iface;
      }
    }
    return parts;
  }

  bad(url, "transport \"" + std::string(scheme) + "\"", "socketcan or udp");
}

std::unique_ptr<CanBus> open_bus(std::string_view url) {
  const BusUrlParts parts = parse_bus_url(url);
  if (parts.transport == BusUrlParts::Transport::kSocketCan) {
    return std::make_unique<SocketCanBus>(parts.interface, parts.fd, std::string(url));
  }
  UdpBusOptions options;
  options.group = parts.group;
  options.port = parts.port;
  options.iface = parts.iface;
  options.ttl = parts.ttl;
  options.fd = parts.fd;
  return std::make_unique<UdpBus>(options, std::string(url));
}

}  // namespace egomi::can
