/** @file
GnuplotPng: renders a PNG (or an SVG or PDF) with the external gnuplot
program, atomically (the file appears under its final name only when
complete). Used by the plots of io/ and the hydraulic examples. */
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

/** The image format of `path` by its extension, case-insensitive: "png", "svg" or
"pdf"; "" for any other (or none). */
std::string imageFormatOf(const std::string& path);

/** As renderPngWithGnuplot, in the format of `path`'s extension (imageFormatOf):
png as there, svg with the svg terminal, pdf with pdfcairo (width × height px at
72 px per inch, so text has the PNG's proportions). @throws std::runtime_error
for another extension, a missing gnuplot or a gnuplot failure. */
void renderImageWithGnuplot(const std::string& path, const std::string& plotCommands, int width = 1000,
                            int height = 700);

/** Runs gnuplot on `plotCommands` (everything after `set terminal` and
`set output`, e.g. "plot 'a.csv' using 1:2 with lines") writing `pngPath`
through a temporary file and a rename. Uses the pngcairo terminal, or png if
cairo is missing. @throws std::runtime_error with a clear message if gnuplot is
not installed or fails. */
void renderPngWithGnuplot(const std::string& pngPath, const std::string& plotCommands, int width = 1000,
                          int height = 700);

}  // namespace amt
