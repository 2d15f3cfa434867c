// The tracker poses its model with the model's own kinematics
// (core/model/kinematic_chain.h), the same code the metrics use to fit the model's
// DOF to the ground truth.
#pragma once

#include "core/model/kinematic_chain.h"
