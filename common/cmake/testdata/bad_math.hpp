#pragma once
// A math file that breaks the split (the negative case of math.includes_only_math's check).
#include <vector>
#include <yaml-cpp/yaml.h>
#include "teleop/config/experiment_config.hpp"
