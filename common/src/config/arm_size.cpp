#include "teleop/config/arm_size.hpp"

#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "teleop/model/arm_model.hpp"
#include "teleop/model/urdf_chain.hpp"

namespace teleop {

namespace {
/// n and P_b of a URDF chain, loaded once per (file, base_link, tip_link): the loader sizes every
/// list with them, and the base parameters take a QR of a stacked regressor (base_parameters.hpp).
std::pair<int, int> chain_sizes(const ArmConfig& arm) {
  static std::mutex mutex;
  static std::map<std::string, std::pair<int, int>> cache;
  const std::string key = arm.urdf_path + '\n' + arm.base_link + '\n' + arm.tip_link;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const ArmModel model = ArmModel::chain(load_urdf_chain(arm.urdf_path, arm.base_link, arm.tip_link));
    it = cache.emplace(key, std::make_pair(model.joints(), model.base_params())).first;
  }
  return it->second;
}
}  // namespace

int arm_joint_count(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kTwoLink: return 2;  // the thesis's planar arm (4.3)
    case ArmModelKind::kLinear: return static_cast<int>(arm.J.size());  // J = diag(arm.J) (6.9)
    case ArmModelKind::kChain: return chain_sizes(arm).first;  // the chain's movable joints (urdf_chain.hpp)
  }
  return 0;
}

int arm_param_count(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kTwoLink: return 5;  // theta = [th1..th5] (4.3)
    case ArmModelKind::kLinear: return 2 * arm_joint_count(arm);  // theta = [J, damping]
    case ArmModelKind::kChain: return chain_sizes(arm).second;  // the adapted base parameters theta_b
  }
  return 0;
}

bool adapts_arm_params(ControllerType type) {
  return type == ControllerType::kArc || type == ControllerType::kHashemzadeh;
}

}  // namespace teleop
