#include "teleop/node/udp_buffers.hpp"

#include <dirent.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>

namespace teleop::node {
namespace {

int sock_int(int fd, int opt) {
  int v = 0;
  socklen_t len = sizeof v;
  return getsockopt(fd, SOL_SOCKET, opt, &v, &len) == 0 ? v : -1;
}

}  // namespace

UdpReceiveBuffers udp_receive_buffers() {
  UdpReceiveBuffers b;
  if (DIR* d = opendir("/proc/self/fd")) {
    const int self = dirfd(d);
    while (const dirent* e = readdir(d)) {
      char* end = nullptr;
      const long fd = std::strtol(e->d_name, &end, 10);
      if (end == e->d_name || *end != '\0' || fd == self) continue;
      struct stat st {};
      if (fstat(static_cast<int>(fd), &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
      const int dom = sock_int(static_cast<int>(fd), SO_DOMAIN);
      if ((dom != AF_INET && dom != AF_INET6) || sock_int(static_cast<int>(fd), SO_TYPE) != SOCK_DGRAM) continue;
      const std::int64_t rcv = sock_int(static_cast<int>(fd), SO_RCVBUF);
      if (rcv < 0) continue;
      b.min_bytes = b.sockets == 0 ? rcv : std::min(b.min_bytes, rcv);
      b.max_bytes = std::max(b.max_bytes, rcv);
      ++b.sockets;
    }
    closedir(d);
  }
  std::ifstream f("/proc/sys/net/core/rmem_max");
  if (!(f >> b.rmem_max)) b.rmem_max = -1;
  return b;
}

double buffered_seconds(const UdpReceiveBuffers& b, double datagrams_per_s) {
  if (!(datagrams_per_s > 0.0)) return std::numeric_limits<double>::infinity();
  return static_cast<double>(b.min_bytes / kDatagramBufferBytes) / datagrams_per_s;
}

std::string udp_buffer_line(const UdpReceiveBuffers& b, double datagrams_per_s, bool& warn) {
  char s[512];
  if (b.sockets == 0) {
    warn = false;
    std::snprintf(s, sizeof s, "no UDP sockets (Cyclone over shared memory only?)");
    return s;
  }
  const double held = buffered_seconds(b, datagrams_per_s);
  warn = held < kMinBufferedStallS;
  std::snprintf(s, sizeof s,
                "UDP receive buffers: %d socket(s), %lld-%lld bytes (net.core.rmem_max %lld): %lld datagrams, "
                "%.0f ms of this process's ~%.0f datagrams/s%s",
                b.sockets, static_cast<long long>(b.min_bytes), static_cast<long long>(b.max_bytes),
                static_cast<long long>(b.rmem_max), static_cast<long long>(b.min_bytes / kDatagramBufferBytes),
                1e3 * held, datagrams_per_s,
                warn ? ": a longer stall drops datagrams; raise net.core.rmem_max (sysctl -w net.core.rmem_max=4194304) "
                       "and Cyclone's Internal/SocketReceiveBufferSize max (config/cyclonedds/*.xml)"
                     : "");
  return s;
}

}  // namespace teleop::node
