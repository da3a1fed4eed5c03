#include "control/ControllerSpec.h"

#include "control/AmtShiftController.h"
#include "control/PluginController.h"
#include "core/InputError.h"

namespace amt {

const std::vector<std::string>& controllerTypes() {
    static const std::vector<std::string> t{"amt_shift", "plugin"};
    return t;
}

std::unique_ptr<Controller> makeController(const ControllerSpec& spec) {
    if (spec.type == "amt_shift") return makeAmtShift(spec);
    if (spec.type == "plugin") {
        std::vector<std::pair<std::string, double>> params;
        for (const ControllerSetting& s : spec.parameters) params.emplace_back(s.key, s.value);
        try {
            return std::make_unique<PluginController>(spec.plugin, params);
        } catch (const std::runtime_error& e) {
            throw InputError(spec.origin, spec.pluginLine, "controller.plugin", e.what());
        }
    }
    throw InputError(spec.origin, spec.typeLine, "controller.type", "unknown controller type '" + spec.type + "'");
}

}  // namespace amt
