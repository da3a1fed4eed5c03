#include "control/PluginController.h"

#include <dlfcn.h>

#include <stdexcept>

namespace amt {

bool commandByName(const std::string& name, Command& out) {
    for (int k = 0; k < kNumCommands; ++k)
        if (name == commandName(Command(k))) {
            out = Command(k);
            return true;
        }
    return false;
}

PluginController::PluginController(const std::string& path, const std::vector<std::pair<std::string, double>>& params) {
    // RTLD_LOCAL: two plugins may use the same symbol names.
    lib_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!lib_) {
        const char* why = dlerror();
        throw std::runtime_error("cannot load plugin: " + std::string(why ? why : "?"));
    }
    auto fail = [this](const std::string& why) {
        if (self_ && api_) api_->destroy(self_);
        dlclose(lib_);
        throw std::runtime_error(why);
    };
    auto entry = reinterpret_cast<amt_controller_entry_fn>(dlsym(lib_, "amt_controller_entry"));
    if (!entry) fail("the library exports no amt_controller_entry");
    api_ = entry();
    if (!api_) fail("amt_controller_entry returned NULL");
    if (api_->abi_version != AMT_CONTROLLER_ABI_VERSION)
        fail("built for controller ABI version " + std::to_string(api_->abi_version) + ", this amtsim has " +
             std::to_string(AMT_CONTROLLER_ABI_VERSION) + " (rebuild it against amt_controller.h)");
    if (!api_->create || !api_->destroy || !api_->init || !api_->step || api_->n_states < 0 || api_->n_inputs < 0 ||
        api_->n_outputs < 0)
        fail("incomplete amt_controller (create, destroy, init and step are required)");
    for (int i = 0; i < api_->n_inputs; ++i) inputs_.emplace_back(api_->input_names[i]);
    for (int j = 0; j < api_->n_outputs; ++j) {
        Command c;
        const std::string o = api_->output_names[j];
        if (!commandByName(o, c)) fail("unknown output '" + o + "' (expected T_e, p_cp, i_1 or i_2)");
        for (const Command d : outputs_)
            if (d == c) fail("output '" + o + "' named twice");
        outputs_.push_back(c);
    }
    std::vector<const char*> keys;
    std::vector<double> values;
    for (const auto& [k, v] : params) {
        keys.push_back(k.c_str());
        values.push_back(v);
    }
    char err[256] = {0};
    self_ = api_->create(int(keys.size()), keys.data(), values.data(), err, int(sizeof err));
    if (!self_) fail(err[0] ? std::string(err) : "the plugin refused its parameters");
}

PluginController::~PluginController() {
    if (self_) api_->destroy(self_);
    if (lib_) dlclose(lib_);
}

}  // namespace amt
