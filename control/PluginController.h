/** @file
PluginController: a controller loaded from a user's shared library through
the C ABI of control/amt_controller.h (dlopen; the library stays loaded while
the controller lives). */
#pragma once

#include "control/Controller.h"
#include "control/amt_controller.h"

#include <string>
#include <utility>
#include <vector>

namespace amt {

class PluginController : public Controller {
public:
    /** Loads `path` and creates an instance with `params` (key, value [SI]).
    @throws std::runtime_error (one line, the reason) if the library does not
    load, has no amt_controller_entry, was built for another ABI version,
    names an unknown output, or refuses its parameters */
    PluginController(const std::string& path, const std::vector<std::pair<std::string, double>>& params);
    ~PluginController() override;
    PluginController(const PluginController&) = delete;
    PluginController& operator=(const PluginController&) = delete;

    std::string name() const override { return api_->name ? api_->name : "plugin"; }
    const std::vector<std::string>& inputs() const override { return inputs_; }
    const std::vector<Command>& outputs() const override { return outputs_; }
    int numStates() const override { return api_->n_states; }
    void initialize(double* x, double* u) const override { api_->init(self_, x, u); }
    void step(double t, const double* y, double* x, double* u) const override { api_->step(self_, t, y, x, u); }
    int mode(const double* x) const override { return api_->mode ? api_->mode(self_, x) : 0; }

private:
    void* lib_ = nullptr;
    const amt_controller* api_ = nullptr;
    void* self_ = nullptr;
    std::vector<std::string> inputs_;
    std::vector<Command> outputs_;
};

/** The command named `name` (T_e, p_cp, i_1, i_2); false if none. */
bool commandByName(const std::string& name, Command& out);

}  // namespace amt
