/** @file
Conversions between the library's values and Python's: JSON as Python objects (what a
command writes as a file, returned instead), a trace's columns as numpy arrays, the
`set=` argument as `key=value` assignments. */
#pragma once

#include "core/Recorder.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace amt::py {

/** `j` as dicts, lists, str, int, float, bool and None; a non-finite number is None, as the
command's JSON file writes it (null). */
pybind11::object toPython(const nlohmann::json& j);

/** The columns of a trace: "trace" {time and each signal: a numpy array; a discrete signal's
(gear_state, clutch_state) the names the CSV writes} and "units" {signal: unit}. */
pybind11::dict traceToPython(const Recorder& trace);

/** A numpy float64 array copied from `v`. */
pybind11::array_t<double> toArray(const std::vector<double>& v);
/** A numpy str array of `names` (a discrete signal's state names). */
pybind11::object toStringArray(const std::vector<std::string>& names);

/** `set=`: None, a dict {key: value} or a sequence of "key=value" strings, as assignments in
order (a float with 17 significant digits, a bool as true/false). */
std::vector<std::string> assignments(const pybind11::object& set);

/** None or a path (str or os.PathLike) as a string; "" for None. */
std::string pathOrEmpty(const pybind11::object& o);
/** None, a path or a sequence of paths, as strings. */
std::vector<std::string> strings(const pybind11::object& o);

}  // namespace amt::py
