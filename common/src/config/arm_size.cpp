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
  ParamList theta_b;  ///< the URDF inertials' base parameters, base().reduce(chain.pi)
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
    const ParamVec theta_b = model.base().reduce(chain->pi);
    ParamList theta_b_list(theta_b.data(), theta_b.data() + theta_b.size());
    it = cache.emplace(key, LoadedChain{std::move(chain), model.joints(), model.base_params(), std::move(theta_b_list)})
             .first;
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

ParamList arm_true_params(const ArmConfig& arm) {
  switch (arm.model) {
    case ArmModelKind::kTwoLink: {
      const ParamVec th = ArmModel::two_link_theta(arm.m1, arm.m2, arm.l1, arm.l2);  // (4.3)
      return ParamList(th.data(), th.data() + th.size());
    }
    case ArmModelKind::kLinear: {  // [J, damping] (6.9)
      ParamList th = arm.J;
      th.insert(th.end(), arm.damping.begin(), arm.damping.end());
      return th;
    }
    case ArmModelKind::kChain: return loaded_chain(arm).theta_b;
  }
  return {};
}

int two_link_base_param_count(double g, CoriolisForm form) {
  static std::mutex mutex;
  static std::map<std::pair<double, int>, int> cache;  // a QR per (g, coriolis), as arm_model keeps
  const std::pair<double, int> key{g, static_cast<int>(form)};
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, ArmModel::two_link(g, form).base_params()).first;
  return it->second;
}

bool adapts_arm_params(ControllerType type) {
  return type == ControllerType::kArc || type == ControllerType::kHashemzadeh;
}

}  // namespace teleop
