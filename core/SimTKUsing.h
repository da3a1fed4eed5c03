/** @file
Using-declarations for the SimTK names the project's sources use, included by
.cpp files only. `using namespace SimTK` is avoided on purpose: SimTK's
catch-all comparison templates (common.h) then hijack enum comparisons inside
Eigen and fmt and break their constexpr code. */
#pragma once

#include "core/SimbodyGuard.h"

namespace amt {
using SimTK::Body;
using SimTK::Constraint;
using SimTK::CPodes;
using SimTK::CPodesIntegrator;
using SimTK::DiscreteVariableIndex;
using SimTK::Force;
using SimTK::Function;
using SimTK::GeneralForceSubsystem;
using SimTK::Inertia;
using SimTK::Infinity;
using SimTK::Integrator;
using SimTK::MassProperties;
using SimTK::Matrix;
using SimTK::MobilizedBody;
using SimTK::MobilizedBodyIndex;
using SimTK::MobilizerUIndex;
using SimTK::MultibodySystem;
using SimTK::Real;
using SimTK::RungeKuttaMersonIntegrator;
using SimTK::ScheduledEventHandler;
using SimTK::SimbodyMatterSubsystem;
using SimTK::SpatialVec;
using SimTK::Stage;
using SimTK::State;
using SimTK::Subsystem;
using SimTK::TimeStepper;
using SimTK::Transform;
using SimTK::TriggeredEventHandler;
using SimTK::Value;
using SimTK::Vec3;
using SimTK::Vector;
using SimTK::Vector_;
using SimTK::VectorView;
}  // namespace amt
