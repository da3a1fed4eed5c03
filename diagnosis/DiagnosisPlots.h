/** @file
DiagnosisPlots: the PNGs of a diagnosis (gnuplot, io/GnuplotPng.h):
the signal × phase gap map and, for the worst cells, measured vs nominal vs
corrected traces. */
#pragma once

#include "diagnosis/Diagnosis.h"

#include <string>
#include <vector>

namespace amt {

/** Writes DIR/gap_map.png (the where.table of `r.report`, log colour scale)
and DIR/trace_<signal>.png per worst cell. Returns the files written.
@throws std::runtime_error if gnuplot fails */
std::vector<std::string> writeDiagnosisPlots(const DiagnosisResult& r, const std::string& dir);

}  // namespace amt
