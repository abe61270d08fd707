#include "teleop/config/arm_size.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "teleop/model/arm_model.hpp"
#include "teleop/model/urdf_chain.hpp"

namespace teleop {

namespace {
/// A URDF chain, its n and P_b, loaded once per (file, base_link, tip_link): the loader sizes every
/// list with them and checks the limits against it, and the base parameters take a QR of a stacked
/// regressor (base_parameters.hpp).
struct LoadedChain {
  std::shared_ptr<const SerialChain> chain;
  int n, P_b;
};

const LoadedChain& loaded_chain(const ArmConfig& arm) {
  static std::mutex mutex;
  static std::map<std::string, LoadedChain> cache;  // map: entries stay put
  const std::string key = arm.urdf_path + '\n' + arm.base_link + '\n' + arm.tip_link;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const ArmModel model = ArmModel::chain(load_urdf_chain(arm.urdf_path, arm.base_link, arm.tip_link));
    auto chain = std::make_shared<const SerialChain>(*model.serial_chain());
    it = cache.emplace(key, LoadedChain{std::move(chain), model.joints(), model.base_params()}).first;
  }
  return it->second;
}
}  // namespace

int arm_joint_count(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kTwoLink: return 2;  // the thesis's planar arm (4.3)
    case ArmModelKind::kLinear: return static_cast<int>(arm.J.size());  // J = diag(arm.J) (6.9)
    case ArmModelKind::kChain: return loaded_chain(arm).n;  // the chain's movable joints (urdf_chain.hpp)
  }
  return 0;
}

int arm_param_count(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kTwoLink: return 5;  // theta = [th1..th5] (4.3)
    case ArmModelKind::kLinear: return 2 * arm_joint_count(arm);  // theta = [J, damping]
    case ArmModelKind::kChain: return loaded_chain(arm).P_b;  // the adapted base parameters theta_b
  }
  return 0;
}

int arm_target_param_count(const ArmConfig& arm) {
  if (arm.model == ArmModelKind::kChain) return kLinkInertialParams * arm_joint_count(arm);  // 10 n standard
  return arm_param_count(arm);  // two_link, linear: theta itself
}

const SerialChain& arm_chain(const ArmConfig& arm) { return *loaded_chain(arm).chain; }

bool adapts_arm_params(ControllerType type) {
  return type == ControllerType::kArc || type == ControllerType::kHashemzadeh;
}

}  // namespace teleop
