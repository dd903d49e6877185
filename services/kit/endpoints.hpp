// Opening a catalogued topic (services/topics.hpp): name, type and QoS come from one place.
#pragma once

#include "services/bus/participant.hpp"
#include "services/topics.hpp"

namespace ridanet::kit {

template <class T>
bus::Writer<T> open_writer(bus::Participant& p, const topics::Topic<T>& t) {
  return p.writer<T>(t.name, t.qos());
}

template <class T>
bus::Reader<T> open_reader(bus::Participant& p, const topics::Topic<T>& t,
                           typename bus::Reader<T>::Handlers handlers = {}) {
  return p.reader<T>(t.name, t.qos(), std::move(handlers));
}

}  // namespace ridanet::kit
