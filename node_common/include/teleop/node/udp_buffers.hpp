#pragma once
// The kernel receive buffers of this process's UDP sockets (Cyclone's: DDS over UDP), read back
// after the participant exists, and what they hold at the process's datagram rate. The kernel caps
// SO_RCVBUF at net.core.rmem_max without an error and Cyclone (SocketReceiveBufferSize min
// "default") goes on with what it got; a buffer too small for a stall shows as dropped datagrams
// (netstat -su: receive buffer errors) and, for a reliable stream, as samples the writer's history
// no longer holds. This says which it is in the process's log instead.
#include <cstdint>
#include <string>

namespace teleop::node {

/// What one datagram of the project's messages costs a loopback socket's buffer (skb truesize;
/// measured on Linux 6.x for 300-600 B payloads: 100 queued datagrams = 128 000 bytes).
constexpr std::int64_t kDatagramBufferBytes = 1280;
/// A buffer should hold at least this long of the process's datagrams (this VM's host stalls: 10-75 ms).
constexpr double kMinBufferedStallS = 0.1;

struct UdpReceiveBuffers {
  int sockets = 0;             ///< UDP (IPv4/IPv6) sockets of this process
  std::int64_t min_bytes = 0;  ///< the smallest SO_RCVBUF among them, as the kernel holds it (2x the request)
  std::int64_t max_bytes = 0;
  std::int64_t rmem_max = -1;  ///< /proc/sys/net/core/rmem_max, -1 if unreadable
};

/// Scans /proc/self/fd for UDP sockets and reads their SO_RCVBUF.
UdpReceiveBuffers udp_receive_buffers();

/// How long `min_bytes` lasts at `datagrams_per_s` (seconds; infinity for a rate <= 0).
double buffered_seconds(const UdpReceiveBuffers& b, double datagrams_per_s);

/// One log line: sockets, bytes, rmem_max and the seconds of datagrams they hold; `warn` is set
/// when that is below kMinBufferedStallS (then the line says how to raise it).
std::string udp_buffer_line(const UdpReceiveBuffers& b, double datagrams_per_s, bool& warn);

}  // namespace teleop::node
