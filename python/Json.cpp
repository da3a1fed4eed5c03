#include "python/Json.h"

#include "core/InputError.h"

#include <fmt/format.h>

#include <cmath>

namespace amt::py {

namespace pyb = pybind11;
using namespace pybind11::literals;

pyb::object toPython(const nlohmann::json& j) {
    switch (j.type()) {
        case nlohmann::json::value_t::null: return pyb::none();
        case nlohmann::json::value_t::boolean: return pyb::bool_(j.get<bool>());
        case nlohmann::json::value_t::number_integer: return pyb::int_(j.get<long long>());
        case nlohmann::json::value_t::number_unsigned: return pyb::int_(j.get<unsigned long long>());
        case nlohmann::json::value_t::number_float: {
            const double v = j.get<double>();
            return std::isfinite(v) ? pyb::object(pyb::float_(v)) : pyb::object(pyb::none());
        }
        case nlohmann::json::value_t::string: return pyb::str(j.get_ref<const std::string&>());
        case nlohmann::json::value_t::array: {
            pyb::list l;
            for (const nlohmann::json& e : j) l.append(toPython(e));
            return std::move(l);
        }
        case nlohmann::json::value_t::object: {
            pyb::dict d;
            for (auto it = j.begin(); it != j.end(); ++it) d[pyb::str(it.key())] = toPython(it.value());
            return std::move(d);
        }
        default: return pyb::none();  // binary or discarded: never in the library's JSON
    }
}

pyb::array_t<double> toArray(const std::vector<double>& v) {
    pyb::array_t<double> a(pyb::ssize_t(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

pyb::object toStringArray(const std::vector<std::string>& names) {
    pyb::list l;
    for (const std::string& s : names) l.append(s);
    return pyb::module_::import("numpy").attr("array")(l, "dtype"_a = "str");
}

pyb::dict traceToPython(const Recorder& trace) {
    pyb::dict columns, units;
    columns["time"] = toArray(trace.getTime());
    units["time"] = "s";
    for (const Signal& sg : trace.getSignals()) {
        columns[pyb::str(sg.name)] =
            sg.text ? toStringArray(trace.getTextColumn(sg.name)) : pyb::object(toArray(trace.getColumn(sg.name)));
        units[pyb::str(sg.name)] = sg.unit;
    }
    pyb::dict out;
    out["trace"] = columns;
    out["units"] = units;
    return out;
}

std::vector<std::string> assignments(const pyb::object& set) {
    std::vector<std::string> out;
    if (set.is_none()) return out;
    if (pyb::isinstance<pyb::dict>(set)) {
        for (const auto& kv : set.cast<pyb::dict>()) {
            const std::string key = pyb::str(kv.first);
            const pyb::handle v = kv.second;
            std::string value;
            if (pyb::isinstance<pyb::bool_>(v))
                value = v.cast<bool>() ? "true" : "false";
            else if (pyb::isinstance<pyb::int_>(v))
                value = pyb::str(v);
            else if (pyb::isinstance<pyb::float_>(v))
                value = fmt::format("{:.17g}", v.cast<double>());
            else if (pyb::isinstance<pyb::str>(v))
                value = v.cast<std::string>();
            else if (pyb::hasattr(v, "__float__"))  // numpy scalars
                value = fmt::format("{:.17g}", pyb::float_(pyb::reinterpret_borrow<pyb::object>(v)).cast<double>());
            else
                throw InputError("set", 0, key, "the value must be a number, a bool or a string");
            out.push_back(key + "=" + value);
        }
        return out;
    }
    if (pyb::isinstance<pyb::str>(set)) return {set.cast<std::string>()};
    for (const pyb::handle a : set) {
        if (!pyb::isinstance<pyb::str>(a))
            throw InputError("set", 0, "", "give a dict {key: value} or a list of \"key=value\" strings");
        out.push_back(a.cast<std::string>());
    }
    return out;
}

std::string pathOrEmpty(const pyb::object& o) {
    if (o.is_none()) return "";
    return pyb::str(pyb::module_::import("os").attr("fspath")(o));
}

std::vector<std::string> strings(const pyb::object& o) {
    if (o.is_none()) return {};
    if (pyb::isinstance<pyb::str>(o) || pyb::hasattr(o, "__fspath__")) return {pathOrEmpty(o)};
    std::vector<std::string> out;
    for (const pyb::handle h : o) out.push_back(pathOrEmpty(pyb::reinterpret_borrow<pyb::object>(h)));
    return out;
}

}  // namespace amt::py
