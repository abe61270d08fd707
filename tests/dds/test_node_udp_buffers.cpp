// The UDP receive buffer report of the runtime processes (node_common/udp_buffers.hpp): it finds
// this process's UDP sockets and reads back what the kernel granted, and the held time follows
// from the bytes and the datagram rate.
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "teleop/node/udp_buffers.hpp"

namespace teleop::node {
namespace {

struct UdpSocket {
  explicit UdpSocket(int request) : fd(socket(AF_INET, SOCK_DGRAM, 0)) {
    if (fd >= 0 && request > 0) setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &request, sizeof request);
  }
  ~UdpSocket() {
    if (fd >= 0) close(fd);
  }
  int granted() const {
    int v = 0;
    socklen_t len = sizeof v;
    getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &v, &len);
    return v;
  }
  int fd;
};

TEST(UdpBuffers, FindsThisProcesssUdpSocketsAndTheirGrantedSize) {
  const UdpReceiveBuffers none = udp_receive_buffers();
  UdpSocket small(64 * 1024), large(256 * 1024);
  ASSERT_GE(small.fd, 0);
  ASSERT_GE(large.fd, 0);
  const int tcp = socket(AF_INET, SOCK_STREAM, 0);  // not a UDP socket: not counted
  const UdpReceiveBuffers b = udp_receive_buffers();
  close(tcp);
  EXPECT_EQ(b.sockets, none.sockets + 2);
  EXPECT_LE(b.min_bytes, small.granted());
  EXPECT_GE(b.max_bytes, large.granted());
  EXPECT_GT(large.granted(), small.granted());  // the kernel kept the requests apart (both below rmem_max)
  std::ifstream f("/proc/sys/net/core/rmem_max");
  long long rmem = -1;
  f >> rmem;
  EXPECT_EQ(b.rmem_max, rmem);
}

TEST(UdpBuffers, HeldTimeIsDatagramsOverRate) {
  UdpReceiveBuffers b;
  b.sockets = 3;
  b.min_bytes = 1000 * kDatagramBufferBytes + 7;  // a part datagram does not count
  b.max_bytes = b.min_bytes;
  EXPECT_DOUBLE_EQ(buffered_seconds(b, 10000.0), 0.1);
  EXPECT_DOUBLE_EQ(buffered_seconds(b, 20000.0), 0.05);
  EXPECT_TRUE(std::isinf(buffered_seconds(b, 0.0)));
  bool warn = false;
  udp_buffer_line(b, 5000.0, warn);  // 0.2 s held
  EXPECT_FALSE(warn);
  const std::string line = udp_buffer_line(b, 20000.0, warn);  // 50 ms < kMinBufferedStallS
  EXPECT_TRUE(warn);
  EXPECT_NE(line.find("net.core.rmem_max"), std::string::npos);
  EXPECT_NE(line.find("50 ms"), std::string::npos);
}

}  // namespace
}  // namespace teleop::node
