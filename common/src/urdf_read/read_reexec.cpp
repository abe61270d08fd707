// read_urdf_record for a program built without urdfdom and with libstdc++ linked in
// (TELEOP_LEAN_STARTUP, common/CMakeLists.txt): on the first URDF arm, the process becomes the same
// program built with urdfdom, <this executable>_urdf beside it, with the same arguments (execv), so
// nothing is read or written twice and urdfdom never shares a process with a second libstdc++.
// Only when that program cannot be started does this return (false, naming it).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>
#include <vector>

#include "urdf_record.hpp"

namespace teleop::urdf_read {

bool read_urdf_record(const std::string&, UrdfRecord&, std::string& error) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    error = "cannot find this program's path (/proc/self/exe: " + ec.message() + ") to start its URDF build";
    return false;
  }
  const std::string urdf_program = exe.string() + kUrdfProgramSuffix;
  // This process's arguments, NUL-separated, as it was started.
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string args((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<char*> argv;
  for (std::size_t start = 0; start < args.size();) {
    argv.push_back(&args[start]);
    start = args.find('\0', start);
    if (start == std::string::npos) break;
    ++start;
  }
  if (argv.empty()) {
    error = "cannot read this program's arguments (/proc/self/cmdline) to start " + urdf_program;
    return false;
  }
  std::string argv0 = urdf_program;
  argv[0] = argv0.data();
  argv.push_back(nullptr);
  std::fflush(nullptr);
  execv(urdf_program.c_str(), argv.data());
  error = "cannot start " + urdf_program + " (" + std::strerror(errno) +
          "), the build of this program with urdfdom that reads URDF arms";
  return false;
}

}  // namespace teleop::urdf_read
