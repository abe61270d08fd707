#pragma once
// A SerialChain from a URDF file (parsed with urdfdom), between two links of its tree.
#include <string>

#include "teleop/model/model_error.hpp"
#include "teleop/model/serial_chain.hpp"

namespace teleop {

/// The chain of joints from base_link down to tip_link. Revolute and continuous joints move,
/// fixed joints fold into the next transform (and their links' inertials into the link before);
/// prismatic, floating and planar joints are refused. Every link from the first movable joint's
/// child to tip_link needs an <inertial> (mass 0 only when written). Gravity: (0, 0, -9.81) in the
/// base_link frame (URDF has none; REP 103, z up). Limits from <limit>: continuous joints have
/// q in (-inf, inf); a velocity or effort absent or 0 means no limit (+inf). Throws ModelError naming the file and the
/// link or joint at fault: missing or unparsable file, link not in the file, tip not below base,
/// a refused joint, a link without inertial, no movable joint, more than kMaxJoints, anything urdfdom
/// reports as an error, a non-finite value, M(q) not positive definite at chain_sample_configurations
/// (naming the joint that moves no mass).
SerialChain load_urdf_chain(const std::string& path, const std::string& base_link, const std::string& tip_link);

}  // namespace teleop
