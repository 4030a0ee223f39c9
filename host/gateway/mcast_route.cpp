#include "mcast_route.hpp"

#include <arpa/inet.h>
#include <net/if.h>

#include <cstdint>
#include <fstream>
#include <sstream>

namespace ks::gw {

bool lo_has_multicast_route(const std::string &proc_net_route)
{
    std::istringstream in(proc_net_route);
    std::string line;
    std::getline(in, line);  // header
    const uint32_t mcast = 0xE0000000u, mcast_mask = 0xF0000000u;
    while (std::getline(in, line)) {
        std::istringstream f(line);
        std::string iface, dest, gw, flags, refcnt, use, metric, mask;
        if (!(f >> iface >> dest >> gw >> flags >> refcnt >> use >> metric >> mask) || iface != "lo") continue;
        try {
            // the kernel prints the network-order address as a host-order hex number
            const uint32_t d = ntohl(static_cast<uint32_t>(std::stoul(dest, nullptr, 16)));
            const uint32_t m = ntohl(static_cast<uint32_t>(std::stoul(mask, nullptr, 16)));
            if ((m & ~mcast_mask) == 0 && (mcast & m) == d) return true;
        } catch (...) {
        }
    }
    return false;
}

std::string multicast_diagnosis()
{
    std::string why;
    std::ifstream flags_file("/sys/class/net/lo/flags");
    unsigned long flags = 0;
    if (flags_file >> std::hex >> flags && !(flags & IFF_MULTICAST)) why = "lo is not multicast-capable";
    std::ifstream route_file("/proc/net/route");
    std::stringstream routes;
    routes << route_file.rdbuf();
    if (!lo_has_multicast_route(routes.str())) why += std::string(why.empty() ? "" : " and ") + "there is no route for 224.0.0.0/4 on lo";
    if (why.empty()) return why;
    return why + "; add it with: sudo ip link set lo multicast on; sudo ip route add 224.0.0.0/4 dev lo";
}

}  // namespace ks::gw
