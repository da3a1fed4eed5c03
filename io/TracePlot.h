/** @file
TracePlot: plots chosen signals of one or several TraceTables
(io/TraceCsv.h) against time as a PNG with gnuplot (io/GnuplotPng.h) — the
`amtsim plot` subcommand. Several tables (a record and its simulation) share
the panels: one curve per table and signal, named "signal (label)", table k
drawn with dash type k + 1.

Layouts: `stacked` (one panel per signal) or `overlay` (one panel per unit:
signals of the same SI unit share a panel). Panels share the time axis; the
y label is the quantity and its SI unit (MODEL.md §9), with an SI prefix
chosen from the panel's data (e.g. pressure [MPa], position [mm]); m³/s,
which a prefix would misstate, gets a power-of-ten factor instead. A display
unit (TracePlotOptions::units, e.g. omega → rpm) replaces that choice for the
signals it names; in `overlay`, signals share a panel only if their display
units agree too. Discrete
signals (gear_state, clutch_state) are drawn as steps of their level index,
the y ticks labelled with the state names in order of first appearance;
they always get a panel of their own. */
#pragma once

#include "io/TraceCsv.h"
#include "io/Units.h"

#include <string>
#include <vector>

namespace amt {

struct TracePlotOptions {
    enum class Layout { Stacked, Overlay };
    Layout layout = Layout::Stacked;
    std::string title;                ///< default: the table's origin (file name); several: the labels joined by " vs "
    std::vector<std::string> labels;  ///< one per table, naming its curves; default: each table's origin
    DisplayUnits units;               ///< display unit per quantity prefix (io/Units.h); default SI with a prefix
    int width = 1100;                 ///< [px]
    int panelHeight = 220;            ///< [px] per panel
};

/** The gnuplot commands (after terminal/output) that draw `signals` of `t`.
@throws InputError if `signals` is empty or names an unknown signal (or
`time`), listing the available ones. */
std::string tracePlotCommands(const TraceTable& t, const std::vector<std::string>& signals,
                              const TracePlotOptions& o = {});

/** Number of panels the plot of `signals` has with layout o.layout. */
int tracePlotPanels(const TraceTable& t, const std::vector<std::string>& signals, const TracePlotOptions& o = {});

/** Validates, then renders the image atomically (nothing is written on error),
PNG, SVG or PDF by the path's extension (io/GnuplotPng.h renderImageWithGnuplot).
@throws InputError for bad signals or display units; std::runtime_error if
gnuplot is missing or fails or the extension is none of png, svg, pdf. */
void plotTrace(const TraceTable& t, const std::vector<std::string>& signals, const std::string& pngPath,
               const TracePlotOptions& o = {});

/** Several tables in the same panels (panels and units from the first).
Every signal must be in every table; one table gives exactly the commands of
the single-table overload. @throws InputError naming the table that lacks a
signal, for no table, or for o.labels not one non-empty label per table. */
std::string tracePlotCommands(const std::vector<TraceTable>& ts, const std::vector<std::string>& signals,
                              const TracePlotOptions& o = {});
int tracePlotPanels(const std::vector<TraceTable>& ts, const std::vector<std::string>& signals,
                    const TracePlotOptions& o = {});
void plotTraces(const std::vector<TraceTable>& ts, const std::vector<std::string>& signals, const std::string& pngPath,
                const TracePlotOptions& o = {});

/** gnuplot commands (for renderPngWithGnuplot) of a time overlay of one
channel: `measured` as points, then each of `curves` as a line named by
`names` (the first dashed), y label the channel's SI unit. Used for measured
vs simulated overlays (identify: before/after; diagnose: nominal/corrected). */
std::string overlayPlotCommands(const std::vector<double>& t, const std::vector<double>& measured,
                                const std::vector<std::vector<double>>& curves, const std::vector<std::string>& names,
                                const std::string& channel, const std::string& title);

}  // namespace amt
