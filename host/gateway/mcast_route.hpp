// Why LCM (UDP multicast) may fail to start: LCM's default URL is loopback-only (TTL 0) and needs lo
// to be multicast-capable with a route for 224.0.0.0/4.
#pragma once

#include <string>

namespace ks::gw {

// True when the text of /proc/net/route has a route on lo that covers 224.0.0.0/4.
bool lo_has_multicast_route(const std::string &proc_net_route);

// "" when lo looks ready for LCM; otherwise what is missing and the commands that add it.
// Reads /proc/net/route and /sys/class/net/lo/flags (IFF_MULTICAST).
std::string multicast_diagnosis();

}  // namespace ks::gw
