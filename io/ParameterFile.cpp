#include "io/ParameterFile.h"

#include "io/YamlSupport.h"
#include "model/Effects.h"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>
#include <stdexcept>

namespace amt {

namespace {

using Ty = ParamInfo::Type;

// ---------------------------------------------------------------------------
// Reading one value from YAML into the member its registry entry names
// ---------------------------------------------------------------------------

/// Line to report for a value: its own mark, or the key's line for null values
/// (yaml-cpp marks an empty value at the following line).
int valueLine(const YAML::Node& v, int keyLine) {
    if (!v.IsDefined() || v.IsNull()) return keyLine;
    const int l = detail::lineOf(v);
    return l > 0 ? l : keyLine;
}

void readValue(const ParamInfo& info, const YAML::Node& v, Parameters& target, const std::string& file, int keyLine) {
    const int line = valueLine(v, keyLine);
    const std::string& key = info.key;
    switch (info.type) {
        case Ty::Scalar: {
            const double x = detail::toNumber(v, file, line, key);
            if (auto t = info.checkScalar(x)) throw InputError(file, line, key, *t);
            info.scalar(target) = x;
            return;
        }
        case Ty::Table: {
            if (!v.IsSequence())
                throw InputError(file, line, key,
                                 "expected a table [[x, y], ...] (or [] for none), got " + detail::describe(v));
            detail::Rows rows = detail::toRows(v, file, line, key, "x");
            Table1D t;
            if (!rows.x.empty()) {
                try {
                    t = Table1D(rows.x, rows.y);
                } catch (const std::invalid_argument& e) {  // toRows has checked already; defensive
                    throw InputError(file, line, key, e.what());
                }
            }
            Parameters probe;  // check the table's own rule with row lines
            info.table(probe) = t;
            if (auto viol = info.check(probe)) {
                const int rl = viol->row >= 0 ? rows.lines[static_cast<std::size_t>(viol->row)] : line;
                throw InputError(file, rl, key, viol->text);
            }
            info.table(target) = std::move(t);
            return;
        }
        case Ty::Vector: {
            if (!v.IsSequence())
                throw InputError(file, line, key, "expected a list of numbers [a, b, ...], got " + detail::describe(v));
            std::vector<double> out;
            for (std::size_t i = 0; i < v.size(); ++i)
                out.push_back(detail::toNumber(v[i], file, line, key, fmt::format("element {}", i + 1)));
            Parameters probe;
            info.vector(probe) = out;
            if (auto viol = info.check(probe)) throw InputError(file, line, key, viol->text);
            info.vector(target) = std::move(out);
            return;
        }
        case Ty::String: {
            if (!v.IsDefined() || !v.IsScalar())
                throw InputError(file, line, key, "expected a name, got " + detail::describe(v));
            Parameters probe;
            info.string(probe) = v.Scalar();
            if (auto viol = info.check(probe)) throw InputError(file, line, key, viol->text);
            info.string(target) = v.Scalar();
            return;
        }
    }
}

std::string unknownKeyHint(const std::string& section, const std::string& symbol) {
    // The exact symbol in another section is the strongest hint (right name,
    // wrong section); otherwise the closest symbol of this section.
    for (const ParamInfo& i : Parameters::registry())
        if (i.symbol() == symbol) return " (did you mean '" + i.key + "'?)";
    std::vector<std::string> same;
    for (const ParamInfo& i : Parameters::registry())
        if (i.section() == section) same.push_back(i.symbol());
    const std::string near = detail::closest(symbol, same);
    if (!near.empty()) return " (did you mean '" + section + "." + near + "'?)";
    return "";
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

std::string yamlString(const std::string& s) {
    const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char ch) {
        return std::isalnum(ch) || ch == '_' || ch == '-';
    });
    return plain ? s : nlohmann::json(s).dump();  // a JSON string is a valid YAML double-quoted scalar
}

std::string yamlValue(const ParamInfo& info, const Parameters& p) {
    using detail::fmtNum;
    switch (info.type) {
        case Ty::Scalar: return fmtNum(info.scalarOf(p));
        case Ty::Table: {
            const Table1D& t = info.tableOf(p);
            std::string s = "[";
            for (std::size_t i = 0; i < t.size(); ++i)
                s += (i ? ", [" : "[") + fmtNum(t.x()[i]) + ", " + fmtNum(t.y()[i]) + "]";
            return s + "]";
        }
        case Ty::Vector: {
            const std::vector<double>& v = info.vectorOf(p);
            std::string s = "[";
            for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmtNum(v[i]);
            return s + "]";
        }
        case Ty::String: return yamlString(info.stringOf(p));
    }
    return "";
}

}  // namespace

Parameters parametersFromOptions(const std::string& file, const std::vector<std::string>& sets) {
    Parameters p = Parameters::defaults();
    if (!file.empty()) loadParameterFile(p, file);
    for (const std::string& a : sets) setParameter(p, a);
    p.validate();
    return p;
}

void loadParameterFile(Parameters& p, const std::string& path) {
    const std::string text = detail::readTextFile(path);
    loadParameterString(p, text, path);
}

void loadParameterString(Parameters& p, const std::string& text, const std::string& origin) {
    loadParameterNode(p, detail::parseYaml(text, origin), origin);
}

void loadParameterNode(Parameters& p, const YAML::Node& root, const std::string& origin, bool crossCheck) {
    Parameters copy = p;  // transactional: p changes only on success
    std::map<std::string, int> lines;
    if (root.IsDefined() && !root.IsNull()) {
        if (!root.IsMap())
            throw InputError(origin, detail::lineOf(root), "",
                             "expected a map of sections (drivetrain, clutch, valve, pipeline, oil, actuator, "
                             "gearbox, effects, solver), got " +
                                 detail::describe(root));
        std::set<std::string> seenSections;
        // Range-for copies each (key, value) pair: yaml-cpp's iterator->first
        // refers into a temporary proxy and must not be held by reference.
        for (const auto& kv : root) {
            const YAML::Node secNode = kv.first;
            const YAML::Node body = kv.second;
            const int secLine = detail::lineOf(secNode);
            if (!secNode.IsScalar())
                throw InputError(origin, secLine, "",
                                 "a section name must be a plain word, got " + detail::describe(secNode));
            const std::string sec = secNode.Scalar();
            const auto& secs = Parameters::sections();
            if (std::find(secs.begin(), secs.end(), sec) == secs.end()) {
                std::string hint = detail::didYouMean(sec, secs);
                if (hint.empty() && Parameters::info(sec))
                    hint = " (keys are nested by section: write '" + sec.substr(0, sec.find('.')) + ": {" +
                           sec.substr(sec.find('.') + 1) + ": ...}')";
                throw InputError(origin, secLine, sec, "unknown section" + hint);
            }
            if (!seenSections.insert(sec).second) throw InputError(origin, secLine, sec, "section given twice");
            if (!body.IsDefined() || body.IsNull()) continue;
            if (!body.IsMap())
                throw InputError(origin, valueLine(body, secLine), sec,
                                 "expected a map of " + sec + " parameters, got " + detail::describe(body));
            for (const auto& pv : body) {
                const YAML::Node keyNode = pv.first;
                const YAML::Node valNode = pv.second;
                const int keyLine = detail::lineOf(keyNode);
                if (!keyNode.IsScalar())
                    throw InputError(origin, keyLine, sec,
                                     "a parameter name must be a plain word, got " + detail::describe(keyNode));
                const std::string sym = keyNode.Scalar();
                const std::string key = sec + "." + sym;
                const ParamInfo* pi = Parameters::info(key);
                if (!pi) throw InputError(origin, keyLine, key, "unknown parameter" + unknownKeyHint(sec, sym));
                if (lines.count(key)) throw InputError(origin, keyLine, key, "parameter given twice");
                readValue(*pi, valNode, copy, origin, keyLine);
                lines[key] = keyLine;
            }
        }
    }
    if (crossCheck) copy.validate(origin, lines);
    p = std::move(copy);
}

void setParameter(Parameters& p, const std::string& assignment) {
    static const std::string origin = "--set";
    const auto eq = assignment.find('=');
    if (eq == std::string::npos)
        throw InputError(origin, 0, trim(assignment), "expected section.symbol=value, found no '='");
    const std::string key = trim(assignment.substr(0, eq));
    const std::string value = trim(assignment.substr(eq + 1));
    if (key.empty()) throw InputError(origin, 0, "", "missing key before '=' in '" + assignment + "'");
    const ParamInfo* pi = Parameters::info(key);
    if (!pi) {
        std::string hint = detail::didYouMean(key, Parameters::keys());
        if (hint.empty() && key.find('.') != std::string::npos)
            hint = unknownKeyHint(key.substr(0, key.find('.')), key.substr(key.find('.') + 1));
        if (hint.empty() && key.find('.') == std::string::npos)
            hint = " (keys are section.symbol, e.g. drivetrain.kcg)";
        throw InputError(origin, 0, key, "unknown parameter" + hint);
    }
    YAML::Node node;
    try {
        node = YAML::Load(value);
    } catch (const YAML::Exception& e) {
        throw InputError(origin, 0, key, "YAML syntax error in value '" + value + "': " + e.msg);
    }
    Parameters copy = p;
    try {
        readValue(*pi, node, copy, origin, 0);
    } catch (const InputError& e) {
        throw InputError(origin, 0, e.key(), e.rule());  // a line inside one value means nothing
    }
    p = std::move(copy);
}

std::string parametersToYaml(const Parameters& p) {
    std::ostringstream out;
    out << "# amtsim parameter set (MODEL.md). SI units, gauge pressures.\n"
           "# Each line: value  # [unit] paper|chosen|derived: meaning\n";
    std::string section;
    for (const ParamInfo& i : Parameters::registry()) {
        if (i.section() != section) {
            section = i.section();
            out << section << ":\n";
        }
        std::string line = "  " + i.symbol() + ": " + yamlValue(i, p);
        if (line.size() < 30) line.resize(30, ' ');
        out << line << "  # [" << i.unit << "] " << ParamInfo::sourceName(i.source) << ": " << i.doc << "\n";
    }
    return out.str();
}

nlohmann::json parametersToJson(const Parameters& p) {
    nlohmann::json j = nlohmann::json::object();
    for (const ParamInfo& i : Parameters::registry()) {
        nlohmann::json& slot = j[i.section()][i.symbol()];
        switch (i.type) {
            case Ty::Scalar: slot = i.scalarOf(p); break;
            case Ty::Table: {
                slot = nlohmann::json::array();
                const Table1D& t = i.tableOf(p);
                for (std::size_t k = 0; k < t.size(); ++k) slot.push_back({t.x()[k], t.y()[k]});
                break;
            }
            case Ty::Vector: slot = i.vectorOf(p); break;
            case Ty::String: slot = i.stringOf(p); break;
        }
    }
    return j;
}

const EffectInfo& applyEffectSpec(Parameters& p, const std::string& spec, const std::string& origin) {
    const std::size_t colon = spec.find(':');
    const std::string name = spec.substr(0, colon);
    const EffectInfo& e = findEffect(name, origin);
    Parameters q = p;  // transactional
    if (colon == std::string::npos) {
        for (const EffectParam& ep : e.params) setParameter(q, fmt::format("{}={:.17g}", ep.key, ep.typical));
    } else {
        const std::string body = spec.substr(colon + 1);
        if (body.empty()) throw InputError(origin, 0, name, "expected NAME:param=value[,param=value] after ':'");
        std::size_t start = 0;
        for (;;) {
            const std::size_t comma = body.find(',', start);
            const std::string item = body.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            const std::size_t eq = item.find('=');
            const std::string pname = item.substr(0, eq);
            auto it =
                std::find_if(e.params.begin(), e.params.end(), [&](const EffectParam& ep) { return ep.name == pname; });
            if (it == e.params.end()) {
                std::string list;
                for (const EffectParam& ep : e.params) list += (list.empty() ? "" : ", ") + ep.name;
                throw InputError(origin, 0, name + ":" + pname,
                                 "unknown parameter of " + name + " (has: " + list + ")");
            }
            if (eq == std::string::npos || eq + 1 == item.size())
                throw InputError(origin, 0, name + ":" + pname, "expected param=value");
            try {
                setParameter(q, it->key + "=" + item.substr(eq + 1));
            } catch (const InputError& err) {
                throw InputError(origin, 0, name + ":" + pname, err.rule());
            }
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
    }
    q.validate();
    p = q;
    return e;
}

}  // namespace amt
