#include "relay/xbee_serial.hpp"

#include <cmath>

namespace ridanet::relay {

TimeNs uart_octet_ns(double baud) {
  if (!(baud > 0.0)) return 0;
  return static_cast<TimeNs>(std::llround(xbee::kUartBitsPerOctet * 1e9 / baud));
}

std::size_t api_frame_wire_octets(const XbeeApiFrame& frame, XbeeApiMode mode) {
  if (mode == XbeeApiMode::unescaped) return api_frame_octets(frame);
  return encode_xbee_frame(frame, mode).size();
}

std::size_t api_frame_octets(const XbeeApiFrame& frame) {
  return xbee::kFramingOctets + frame.data.size();
}

}  // namespace ridanet::relay
