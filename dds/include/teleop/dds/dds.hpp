#pragma once
// Umbrella header of the teleop::dds RAII layer over the Cyclone DDS C API.
#include "teleop/dds/entity.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/matched.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/qos.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/waitset.hpp"
#include "teleop/dds/writer.hpp"
