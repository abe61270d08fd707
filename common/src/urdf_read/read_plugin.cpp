// read_urdf_record through the plugin libteleop_urdf_reader.so (urdfdom, console_bridge and
// tinyxml inside it), loaded on the first URDF arm from the folder of the running executable:
// a program that links this instead of teleop_urdf_direct does not load urdfdom at startup.
#include <dlfcn.h>

#include <filesystem>
#include <system_error>

#include "urdf_record.hpp"

namespace teleop::urdf_read {
namespace {

struct Plugin {
  ReadEntry entry = nullptr;
  std::string error;  ///< why entry is nullptr
};

Plugin load_plugin() {
  Plugin p;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string file = (ec ? std::filesystem::path() : exe.parent_path()) / kPluginFile;
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    p.error = "cannot load the URDF reader plugin " + file + " (" + (why ? why : "unknown dlopen error") +
              "; it is built beside this program)";
    return p;
  }
  p.entry = reinterpret_cast<ReadEntry>(dlsym(handle, kPluginEntry));
  if (!p.entry) p.error = "the URDF reader plugin " + file + " has no " + kPluginEntry;
  return p;
}

}  // namespace

bool read_urdf_record(const std::string& path, UrdfRecord& out, std::string& error) {
  static const Plugin plugin = load_plugin();  // once, on the first URDF arm
  if (!plugin.entry) {
    error = plugin.error;
    return false;
  }
  return plugin.entry(path, out, error);
}

}  // namespace teleop::urdf_read
