/** @file
GnuplotPng: renders a PNG with the external gnuplot program, atomically
(the PNG appears under its final name only when complete). Used by the
hydraulic examples. */
#pragma once

#include <string>
#include <vector>

namespace amt {

/** `s` as a gnuplot single-quoted string literal ('' escapes a quote). */
std::string gnuplotQuote(const std::string& s);

/** A gnuplot tic list `('a' 0, 'b' 1, …)`: each name at its index. */
std::string gnuplotLevelTics(const std::vector<std::string>& names);

/** True if `gnuplot` is on PATH. */
bool gnuplotAvailable();

/** Runs gnuplot on `plotCommands` (everything after `set terminal` and
`set output`, e.g. "plot 'a.csv' using 1:2 with lines") writing `pngPath`
through a temporary file and a rename. Uses the pngcairo terminal, or png if
cairo is missing. @throws std::runtime_error with a clear message if gnuplot is
not installed or fails. */
void renderPngWithGnuplot(const std::string& pngPath, const std::string& plotCommands, int width = 1000,
                          int height = 700);

}  // namespace amt
