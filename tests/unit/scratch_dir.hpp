#pragma once
// A test's own scratch directory: created fresh under the temporary directory ($TMPDIR, else /tmp)
// with a unique name (mkdtemp), and removed with all it holds when the object goes, also when an
// assertion ends the test early. Two suites running at once on one host never share a file.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleop::test {

class ScratchDir {
 public:
  /// "<prefix>_<the running test's name>_XXXXXX"; a parameterised test's "Name/3" becomes "Name_3".
  explicit ScratchDir(const std::string& prefix = "teleop_test") {
    std::string name = prefix;
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) name += "_" + std::string(info->name());
    for (char& c : name)
      if (c == '/') c = '_';
    std::string pattern = (std::filesystem::temp_directory_path() / (name + "_XXXXXX")).string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr)
      throw std::runtime_error("cannot create a scratch directory " + pattern + ": " + std::strerror(errno));
    path_ = buf.data();
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// path() / name as a string (the file is not created).
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes text to path() / name (its folders created) and returns that path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

}  // namespace teleop::test
