#pragma once
// ValueNames: the names of a received stream's values for the drop log (runtime::DropLog takes
// a `const char* const*`), built once at start for the arm's n joints: field by field,
// "<field>[j]" for joint j (value f * n + j), e.g. "q_m[6]". Owns its strings; copies and moves
// keep data() valid for the copy's life.
#include <string>
#include <vector>

namespace teleop::node {

class ValueNames {
 public:
  ValueNames() = default;
  /// n_fields fields of n joints each: fields[f] + "[j]".
  ValueNames(const char* const* fields, int n_fields, int n) {
    for (int f = 0; f < n_fields; ++f)
      for (int j = 0; j < n; ++j) names_.push_back(std::string(fields[f]) + "[" + std::to_string(j) + "]");
    point();
  }
  /// `count` names as they are (a stream of fixed size, e.g. theta_ext).
  static ValueNames whole(const char* const* names, int count) {
    ValueNames v;
    v.names_.assign(names, names + count);
    v.point();
    return v;
  }
  ValueNames(const ValueNames& o) : names_(o.names_) { point(); }
  ValueNames& operator=(const ValueNames& o) {
    names_ = o.names_;
    point();
    return *this;
  }
  ValueNames(ValueNames&& o) : names_(std::move(o.names_)) { point(); }
  ValueNames& operator=(ValueNames&& o) {
    names_ = std::move(o.names_);
    point();
    return *this;
  }

  /// size() pointers, valid while this object lives unchanged.
  const char* const* data() const { return ptrs_.data(); }
  std::size_t size() const { return names_.size(); }
  const std::string& operator[](std::size_t i) const { return names_[i]; }

 private:
  void point() {
    ptrs_.clear();
    for (const std::string& s : names_) ptrs_.push_back(s.c_str());
  }
  std::vector<std::string> names_;
  std::vector<const char*> ptrs_;
};

}  // namespace teleop::node
