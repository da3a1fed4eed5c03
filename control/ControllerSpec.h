/** @file
ControllerSpec: a scenario's `controller:` block as plain data (read by
io/Scenario, which checks types and lines), and the factory that makes the
controller it names: the built-in `amt_shift` (control/AmtShiftController.h)
or a plugin (control/PluginController.h). */
#pragma once

#include "control/Controller.h"
#include "control/Sensors.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace amt {

/** One numeric setting of a controller with the line it was given on. */
struct ControllerSetting {
    std::string key;
    double value = 0;  ///< [SI unit of the key]
    int line = 0;
};

/** A shift request: at time t [s], go to gear `gear` (0..6). */
struct ShiftRequest {
    double t = 0;
    int gear = 0;
    int line = 0;
};

struct ControllerSpec {
    std::string type;                           ///< amt_shift | plugin
    std::string plugin;                         ///< path of the plugin's shared library (type plugin)
    double period = 1e-3;                       ///< sample period [s], > 0
    std::vector<ControllerSetting> parameters;  ///< controller.parameters, in file order
    std::vector<ShiftRequest> shifts;           ///< controller.shifts (amt_shift)
    ControllerSensors sensors;                  ///< controller.sensors: what the controller reads through
    std::string origin;                         ///< the scenario file
    int line = 0, typeLine = 0, pluginLine = 0;
};

/** The controller `spec` names. @throws InputError (FILE:LINE: controller.KEY: RULE)
for an unknown parameter or one outside its rule, a plugin that does not load or
whose ABI version differs, or a plugin's refusal of its parameters */
std::unique_ptr<Controller> makeController(const ControllerSpec& spec);

/** Types known to makeController. */
const std::vector<std::string>& controllerTypes();

}  // namespace amt
