#include "teleop/system/controller_factory.hpp"

#include <stdexcept>

#include "teleop/system/arc_controller.hpp"
#include "teleop/system/wave_controller.hpp"
#include "teleop/system/hashemzadeh_controller.hpp"
#include "teleop/system/tdpa_controller.hpp"

namespace teleop {

namespace {
[[noreturn]] void not_built(const char* side) {
  throw std::invalid_argument(std::string("controller.type: this build has no ") + side +
                              " controller for the configured type");
}
}  // namespace

std::unique_ptr<MasterController> make_master_controller(const ExperimentConfig& cfg, double dt) {
  switch (cfg.controller.type) {
    case ControllerType::kArc: return make_arc_master(cfg, dt);
    case ControllerType::kWave: return std::make_unique<WaveMaster>(cfg, dt);
    case ControllerType::kHashemzadeh: return std::make_unique<HashemzadehMaster>(cfg, dt);
    case ControllerType::kTdpa: return std::make_unique<TdpaMaster>(cfg, dt);
    default: break;
  }
  not_built("master");
}

std::unique_ptr<SlaveController> make_slave_controller(const ExperimentConfig& cfg, double dt) {
  switch (cfg.controller.type) {
    case ControllerType::kArc: return make_arc_slave(cfg, dt);
    case ControllerType::kWave: return std::make_unique<WaveSlave>(cfg, dt);
    case ControllerType::kHashemzadeh: return std::make_unique<HashemzadehSlave>(cfg, dt);
    case ControllerType::kTdpa: return std::make_unique<TdpaSlave>(cfg, dt);
    default: break;
  }
  not_built("slave");
}

}  // namespace teleop
