/* A controller plugin built by the test suite (tests/unit/control): a PI loop
   on the engine speed writing the engine torque request, T_e = kp*e + ki*∫e,
   e = w_ref - omega_e. Its integral is its state x[0]; its mode (x[1]) is 1
   once |e| < band. Built against control/amt_controller.h only. With
   -DSPEED_PI_ABI=<n> it claims another ABI version (the mismatch test). */
#include "control/amt_controller.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef SPEED_PI_ABI
#define SPEED_PI_ABI AMT_CONTROLLER_ABI_VERSION
#endif

typedef struct {
    double w_ref, kp, ki, band, t_last;
} speed_pi;

static void* create(int n, const char* const* keys, const double* values, char* err, int errlen) {
    speed_pi* c = (speed_pi*)calloc(1, sizeof(speed_pi));
    c->w_ref = 300;
    c->kp = 2;
    c->ki = 20;
    c->band = 1;
    for (int i = 0; i < n; ++i) {
        if (!strcmp(keys[i], "w_ref")) c->w_ref = values[i];
        else if (!strcmp(keys[i], "kp")) c->kp = values[i];
        else if (!strcmp(keys[i], "ki")) c->ki = values[i];
        else if (!strcmp(keys[i], "band")) c->band = values[i];
        else {
            snprintf(err, (size_t)errlen, "controller.parameters.%s: unknown parameter (known: w_ref, kp, ki, band)",
                     keys[i]);
            free(c);
            return NULL;
        }
    }
    if (c->kp < 0) {
        snprintf(err, (size_t)errlen, "controller.parameters.kp: must be >= 0");
        free(c);
        return NULL;
    }
    return c;
}

static void destroy(void* self) { free(self); }

/* x = {integral of e [rad], mode, time of the last sample [s]}; u = {T_e}. */
static void init(void* self, double* x, double* u) {
    (void)self;
    x[0] = 0;
    x[1] = 0;
    x[2] = 0;
    u[0] = 0;
}

static void step(void* self, double t, const double* y, double* x, double* u) {
    const speed_pi* c = (const speed_pi*)self;
    const double e = c->w_ref - y[0];
    x[0] += e * (t - x[2]);
    x[2] = t;
    x[1] = (e < c->band && e > -c->band) ? 1 : 0;
    u[0] = c->kp * e + c->ki * x[0];
}

static int mode(void* self, const double* x) {
    (void)self;
    return (int)x[1];
}

static const char* const inputs[] = {"omega_e"};
static const char* const outputs[] = {"T_e"};
static const amt_controller api = {SPEED_PI_ABI, "speed_pi", 1, inputs, 1, outputs, 3,
                                   create,       destroy,    init, step,  mode};

const amt_controller* amt_controller_entry(void) { return &api; }
