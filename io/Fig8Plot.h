/** @file
Fig8Plot: the paper's Fig. 8 from a trace — nine panels in three columns,
(a)–(c) the control inputs, (d)–(f) the gearbox actuator, (g)–(i) clutch
position and speeds:

    (a) engine torque T_e [N·m]        (d) p_1, p_2 [MPa]        (g) clutch position x_c2 [mm]
    (b) clutch pressure p_cp [MPa]      (e) piston x_p [mm]       (h) speeds [rpm]
    (c) currents i_1, i_2 [A]           (f) tappets x_1, x_2 [mm] (i) gear and clutch states

Speeds are ωe, ωg1, r2·ωg2 and r2·ωw in rpm as in the paper. With a measured
trace (same MODEL.md §9 names, e.g. a vehicle record) its channels are drawn in
black under the simulated ones where it has them (x_p, x_c2, T_e, p_cp, i_1,
i_2), panel (h) shows the measured speeds and (i) the simulated ones — the
paper's own layout. */
#pragma once

#include "io/TraceCsv.h"

#include <string>
#include <vector>

namespace amt {

/** Signals a trace must have for fig8: T_e p_cp i_1 i_2 p_1 p_2 x_p x_1 x_2
x_c2 omega_e omega_g1 omega_g2 omega_w gear_state clutch_state. */
const std::vector<std::string>& fig8Signals();

/** The fig8Signals() `t` lacks (empty: it can be plotted). */
std::vector<std::string> fig8MissingSignals(const TraceTable& t);

/** gnuplot commands (after terminal/output) of the figure. `r2` is the
second-gear ratio (gearbox.r2) for r2·ωg2 and r2·ωw. @throws InputError if
`simulated` lacks a signal. */
std::string fig8Commands(const TraceTable& simulated, double r2, const std::string& title,
                         const TraceTable* measured = nullptr);

/** Renders the PNG atomically (1500 × 1050 px). @throws InputError for a
missing signal; std::runtime_error if gnuplot is missing or fails. */
void plotFig8(const TraceTable& simulated, double r2, const std::string& pngPath, const std::string& title,
              const TraceTable* measured = nullptr);

}  // namespace amt
