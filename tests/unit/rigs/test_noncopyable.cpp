// Every class that registers callbacks, forces or event handlers referring to
// itself into a Plant or its System is neither copyable nor movable: the
// system calls into the object at its address (core/NonCopyable.h).
#include "core/Plant.h"
#include "forces/UnilateralContact.h"
#include "hydraulics/ActuatorChambers.h"
#include "hydraulics/Pipeline.h"
#include "hydraulics/PressureControlValve.h"
#include "model/ClutchActuator.h"
#include "model/Driveline.h"
#include "model/FrictionClutch.h"
#include "model/GearActuator.h"
#include "model/GearAutomaton.h"
#include "model/GearPair.h"
#include "model/GearboxHydraulics.h"
#include "model/ShaftNetwork.h"
#include "rigs/ValveBench.h"

#include <gtest/gtest.h>

#include <type_traits>

using namespace amt;

namespace {

template <class T>
constexpr bool pinned() {
    return !std::is_copy_constructible_v<T> && !std::is_copy_assignable_v<T> && !std::is_move_constructible_v<T> &&
           !std::is_move_assignable_v<T>;
}

static_assert(pinned<Plant>(), "Plant");
static_assert(pinned<ShaftNetwork>(), "ShaftNetwork");
static_assert(pinned<FrictionClutch>(), "FrictionClutch");
static_assert(pinned<GearPair>(), "GearPair");
static_assert(pinned<GearAutomaton>(), "GearAutomaton");
static_assert(pinned<ClutchActuator>(), "ClutchActuator");
static_assert(pinned<GearActuator>(), "GearActuator");
static_assert(pinned<GearboxHydraulics>(), "GearboxHydraulics");
static_assert(pinned<Driveline>(), "Driveline");
static_assert(pinned<PressureControlValve>(), "PressureControlValve");
static_assert(pinned<Pipeline>(), "Pipeline");
static_assert(pinned<ActuatorChambers>(), "ActuatorChambers");
static_assert(pinned<UnilateralContact>(), "UnilateralContact");
static_assert(pinned<ValveBench>(), "ValveBench");

// The handles are plain values: they are copied into callbacks and members.
static_assert(std::is_trivially_copyable_v<ZBlock>, "ZBlock");
static_assert(std::is_trivially_copyable_v<Mode<ClutchMode>>, "Mode");
static_assert(std::is_trivially_copyable_v<ImpulseTerm>, "ImpulseTerm");

}  // namespace

TEST(NonCopyable, ElementsThatRegisterThemselvesArePinned) {
    // The checks are the static_asserts above; this records that they compiled.
    EXPECT_TRUE(pinned<Driveline>());
    EXPECT_FALSE(pinned<ZBlock>());
}
