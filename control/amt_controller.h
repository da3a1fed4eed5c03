/* amt_controller.h: the C ABI of an amtsim controller plugin (version 1).

A plugin is a shared library that exports

    const amt_controller* amt_controller_entry(void);

returning a static description. The plant samples the controller every period
(scenario key controller.period) with zero-order-hold outputs: at each sample
time t it calls step() with the measured channels y (in the order of
input_names, SI units) and the controller's state x, and holds the outputs u
(in the order of output_names) until the next sample. The whole state of the
controller must be in x (n_states doubles, kept by the simulator in the
plant's discrete state): step() must be a pure function of (t, y, x), so a
run is deterministic and an integrator restart replays it exactly.
Parameters are the scenario's controller.parameters map, passed to create().
This header is C (and C++) and has no other dependency. */
#ifndef AMT_CONTROLLER_H
#define AMT_CONTROLLER_H

#ifdef __cplusplus
extern "C" {
#endif

#define AMT_CONTROLLER_ABI_VERSION 1

typedef struct amt_controller {
    int abi_version; /* AMT_CONTROLLER_ABI_VERSION the plugin was compiled against */
    const char* name;
    /* Measured channels read, by signal name (docs/MODEL.md §9: omega_e, x_p, ...). */
    int n_inputs;
    const char* const* input_names;
    /* Commands written: any of "T_e" [N*m], "p_cp" [Pa], "i_1" [A], "i_2" [A]. */
    int n_outputs;
    const char* const* output_names;
    int n_states;
    /* Builds an instance from the parameters (keys[i] = values[i], SI); on a bad
       parameter returns NULL and writes one line "KEY: RULE" into err (errlen bytes). */
    void* (*create)(int n_params, const char* const* keys, const double* values, char* err, int errlen);
    void (*destroy)(void* self);
    /* The state x and the outputs u before the first sample. */
    void (*init)(void* self, double* x, double* u);
    /* One sample at time t [s]: reads y, updates x in place, writes u. */
    void (*step)(void* self, double t, const double* y, double* x, double* u);
    /* Optional (may be NULL): the discrete mode of x, recorded as ctrl_mode. */
    int (*mode)(void* self, const double* x);
} amt_controller;

typedef const amt_controller* (*amt_controller_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* AMT_CONTROLLER_H */
