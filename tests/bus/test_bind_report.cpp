// What a process of several participants has bound, read back from the kernel
// (services/bus/bind_report.hpp): every UDP socket receives from loopback only. Cyclone binds
// its receive sockets to INADDR_ANY whatever its configuration says, so the bus ties them to
// the profile's interface; a further participant of the same domain opens no socket and is not
// re-scanned (the scan walks the kernel's TCP table), so the tie must hold for all of them.
#include <gtest/gtest.h>

#include "services/bus/bind_report.hpp"
#include "tests/bus/bus_test_support.hpp"

using namespace ridanet;

namespace {

class BindReport : public ::testing::TestWithParam<bus::Vendor> {};

TEST_P(BindReport, EveryUdpSocketOfManyParticipantsIsLoopbackOnly) {
  const auto before = bus::socket_fds_of_this_process();
  std::vector<std::unique_ptr<bus::Participant>> ps;
  for (int i = 0; i < 4; ++i) ps.push_back(bus::Participant::create(GetParam(), 0));
  const auto after = bus::socket_fds_of_this_process();
  EXPECT_GT(after.size(), before.size()) << "the participants opened no socket at all";
  int udp = 0, tied = 0;
  for (const auto& s : bus::sockets_of_this_process()) {
    if (s.protocol.rfind("udp", 0) != 0) continue;
    ++udp;
    EXPECT_TRUE(s.loopback_only()) << s.protocol << " " << s.address << ":" << s.port
                                   << " (device '" << s.device << "') receives from outside lo";
    tied += s.wildcard && s.device == "lo" ? 1 : 0;
  }
  EXPECT_GT(udp, 0);
  // Cyclone's wildcard receive sockets exist and are tied; Fast binds to 127.0.0.1 itself.
  if (GetParam() == bus::Vendor::cyclonedds) {
    EXPECT_GT(tied, 0) << "no wildcard socket was tied";
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, BindReport,
                         ::testing::Values(bus::Vendor::cyclonedds, bus::Vendor::fastdds),
                         test_support::vendor_name);

}  // namespace
