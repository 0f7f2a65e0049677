// open_bus() URL grammar (bus_url.hpp): what it accepts, and error messages that name the
// URL, the wrong part and what was expected.
#include "services/can/bus_url.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

namespace egomi::can {
namespace {

using ::testing::HasSubstr;
using Transport = BusUrlParts::Transport;

TEST(can_bus_url, SocketCan) {
  const BusUrlParts classic = parse_bus_url("socketcan:can0");
  EXPECT_EQ(classic.transport, Transport::kSocketCan);
  EXPECT_EQ(classic.interface, "can0");
  EXPECT_FALSE(classic.fd);
  const BusUrlParts fd = parse_bus_url("socketcan:vcan0?fd=true");
  EXPECT_EQ(fd.interface, "vcan0");
  EXPECT_TRUE(fd.fd);
  EXPECT_FALSE(parse_bus_url("socketcan:vcan0?fd=false").fd);
}

TEST(can_bus_url, UdpDefaults) {
  const BusUrlParts p = parse_bus_url("udp:");
  EXPECT_EQ(p.transport, Transport::kUdp);
  EXPECT_EQ(p.group, "239.74.163.2");
  EXPECT_EQ(p.port, 43113);
  EXPECT_EQ(p.iface, "127.0.0.1");
  EXPECT_EQ(p.ttl, 0);
  EXPECT_FALSE(p.fd);
}

TEST(can_bus_url, UdpGroupPortAndOptions) {
  const BusUrlParts p = parse_bus_url("udp:239.74.163.7:43200?iface=127.0.0.1&ttl=0&fd=true");
  EXPECT_EQ(p.group, "239.74.163.7");
  EXPECT_EQ(p.port, 43200);
  EXPECT_EQ(p.iface, "127.0.0.1");
  EXPECT_EQ(p.ttl, 0);
  EXPECT_TRUE(p.fd);
  const BusUrlParts group_only = parse_bus_url("udp:239.1.2.3");
  EXPECT_EQ(group_only.group, "239.1.2.3");
  EXPECT_EQ(group_only.port, 43113);
  EXPECT_TRUE(parse_bus_url("udp:?fd=true").fd);
  EXPECT_EQ(parse_bus_url("udp:?ttl=1&iface=10.0.0.2").ttl, 1);
}

void expect_rejected(const std::string& url, const std::string& part, const std::string& expected) {
  try {
    parse_bus_url(url);
    ADD_FAILURE() << url << " was accepted";
  } catch (const BusUrlError& e) {
    EXPECT_THAT(e.what(), HasSubstr("\"" + url + "\"")) << url;
    EXPECT_THAT(e.what(), HasSubstr(part)) << url;
    EXPECT_THAT(e.what(), HasSubstr(expected)) << url;
  }
}

TEST(can_bus_url, RejectsWithUrlPartAndExpectation) {
  expect_rejected("can0", "no transport", "socketcan:IFACE");
  expect_rejected("serial:/dev/ttyUSB0", "transport \"serial\"", "socketcan or udp");
  expect_rejected("socketcan:", "missing interface", "socketcan:IFACE");
  expect_rejected("socketcan:averyveryverylongname", "interface", "at most 15 characters");
  expect_rejected("socketcan:vcan0?fd=yes", "fd=\"yes\"", "true or false");
  expect_rejected("socketcan:vcan0?ttl=1", "option \"ttl\"", "fd");
  expect_rejected("socketcan:vcan0?", "empty query", "fd=true");
  expect_rejected("udp:239.74.163.7:0", "port \"0\"", "1..65535");
  expect_rejected("udp:239.74.163.7:70000", "port \"70000\"", "1..65535");
  expect_rejected("udp:239.74.163.7:43x", "port \"43x\"", "1..65535");
  expect_rejected("udp:10.0.0.1:43113", "group \"10.0.0.1\"", "224.0.0.0/4");
  expect_rejected("udp:239.74.163:43113", "group \"239.74.163\"", "224.0.0.0/4");
  expect_rejected("udp:[ff15::1]:43113", "group", "IPv4");
  expect_rejected("udp:?ttl=256", "ttl=\"256\"", "0..255");
  expect_rejected("udp:?ttl=-1", "ttl=\"-1\"", "0..255");
  expect_rejected("udp:?iface=0.0.0.0", "iface=\"0.0.0.0\"", "127.0.0.1");
  expect_rejected("udp:?iface=lo", "iface=\"lo\"", "IPv4 address");
  expect_rejected("udp:?bitrate=1000000", "option \"bitrate\"", "iface, ttl, fd");
  expect_rejected("udp:?fd", "query item \"fd\"", "key=value");
  expect_rejected("udp:?fd=true&fd=false", "given twice", "at most once");
}

TEST(can_bus_url, OpenBusReportsOpenErrorsWithErrno) {
  // SocketCAN is missing on the host (errno 97) or vcan99 does not exist in the guest:
  // either way a BusOpenError with the reason, never a crash.
  try {
    open_bus("socketcan:vcan99");
    ADD_FAILURE() << "socketcan:vcan99 opened";
  } catch (const BusOpenError& e) {
    EXPECT_THAT(e.what(), HasSubstr("socketcan:vcan99"));
    EXPECT_THAT(e.what(),
                ::testing::AnyOf(HasSubstr("not supported"), HasSubstr("No such device")));
  }
  EXPECT_THROW(open_bus("udp:?iface=10.255.255.254"), BusOpenError);  // not a local address
}

TEST(can_bus_url, OpenBusUdpKeepsTheUrlAsName) {
  const std::string url = "udp:239.74.170.9:" + std::to_string(30000 + ::getpid() % 20000);
  const auto bus = open_bus(url);
  EXPECT_EQ(bus->name(), url);
  EXPECT_GE(bus->fd(), 0);
}

}  // namespace
}  // namespace egomi::can
