// IPv4 address checks shared by the backends (pinning) and the deployment loader (hosts).
// Header-only: the backends are libraries below the runtime, and this needs nothing but POSIX.
#pragma once
#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <string>

namespace tandem::transport {

/// True for a dotted-quad IPv4 address ("10.0.0.1"), false for names and anything else.
inline bool is_ipv4_literal(const std::string& text) {
  in_addr a{};
  return inet_pton(AF_INET, text.c_str(), &a) == 1;
}

/// True if `address` is an IPv4 address of one of this machine's (this namespace's) interfaces.
inline bool is_local_ipv4(const std::string& address) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return false;
  bool found = false;
  for (ifaddrs* it = list; it != nullptr && !found; it = it->ifa_next) {
    if (it->ifa_addr == nullptr || it->ifa_addr->sa_family != AF_INET) continue;
    char buf[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(it->ifa_addr)->sin_addr, buf, sizeof buf);
    found = (address == buf);
  }
  freeifaddrs(list);
  return found;
}

}  // namespace tandem::transport
