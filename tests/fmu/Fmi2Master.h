// A co-simulation master of the project's own for the FMU tests (tests/fmu):
// unpacks the .fmu with `cmake -E tar xf`, reads modelDescription.xml with a
// small XML reader, loads the binary with dlopen and drives it through the
// FMI 2.0 functions, collecting what the FMU logs.
#pragma once

#include "fmu/fmi2.h"
#include "io/Scenario.h"

#include <dlfcn.h>

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace amt::testing {

namespace fs = std::filesystem;

/** One XML element: its name, attributes and children (text is dropped). */
struct XmlElement {
    std::string name;
    std::map<std::string, std::string> attrs;
    std::vector<XmlElement> children;
    std::vector<const XmlElement*> all(const std::string& n) const {
        std::vector<const XmlElement*> out;
        for (const XmlElement& c : children)
            if (c.name == n) out.push_back(&c);
        return out;
    }
    const XmlElement* first(const std::string& n) const {
        for (const XmlElement& c : children)
            if (c.name == n) return &c;
        return nullptr;
    }
    bool has(const std::string& a) const { return attrs.count(a) != 0; }
    std::string attr(const std::string& a) const {
        const auto it = attrs.find(a);
        return it == attrs.end() ? "" : it->second;
    }
};

/** Reads well-formed XML: declarations, comments, elements with attributes;
throws std::runtime_error on a malformed document. */
class XmlReader {
public:
    static XmlElement parse(const std::string& text) {
        XmlReader r(text);
        r.skipMisc();
        XmlElement root = r.element();
        r.skipMisc();
        if (r.i_ != text.size()) r.fail("content after the root element");
        return root;
    }

private:
    explicit XmlReader(const std::string& t) : t_(t) {}
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error("XML at offset " + std::to_string(i_) + ": " + what);
    }
    bool starts(const char* s) const { return t_.compare(i_, std::char_traits<char>::length(s), s) == 0; }
    void skipSpace() {
        while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) ++i_;
    }
    void skipPast(const char* end) {
        const std::size_t j = t_.find(end, i_);
        if (j == std::string::npos) fail(std::string("missing ") + end);
        i_ = j + std::char_traits<char>::length(end);
    }
    void skipMisc() {
        for (;;) {
            skipSpace();
            if (starts("<?"))
                skipPast("?>");
            else if (starts("<!--"))
                skipPast("-->");
            else
                return;
        }
    }
    std::string name() {
        const std::size_t b = i_;
        while (i_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[i_])) || t_[i_] == '_' || t_[i_] == ':' ||
                                  t_[i_] == '-' || t_[i_] == '.'))
            ++i_;
        if (b == i_) fail("expected a name");
        return t_.substr(b, i_ - b);
    }
    static std::string decode(const std::string& s) {
        std::string out;
        for (std::size_t k = 0; k < s.size(); ++k) {
            if (s[k] != '&') {
                out += s[k];
                continue;
            }
            const std::size_t e = s.find(';', k);
            const std::string ent = s.substr(k + 1, e - k - 1);
            if (ent == "amp")
                out += '&';
            else if (ent == "lt")
                out += '<';
            else if (ent == "gt")
                out += '>';
            else if (ent == "quot")
                out += '"';
            else if (ent == "apos")
                out += '\'';
            else if (!ent.empty() && ent[0] == '#')
                out += char(std::stoi(ent.substr(1)));
            else
                throw std::runtime_error("unknown entity &" + ent + ";");
            k = e;
        }
        return out;
    }
    XmlElement element() {
        if (!starts("<")) fail("expected an element");
        ++i_;
        XmlElement e;
        e.name = name();
        for (;;) {
            skipSpace();
            if (starts("/>")) {
                i_ += 2;
                return e;
            }
            if (starts(">")) {
                ++i_;
                break;
            }
            const std::string a = name();
            skipSpace();
            if (!starts("=")) fail("expected = after " + a);
            ++i_;
            skipSpace();
            const char q = t_[i_];
            if (q != '"' && q != '\'') fail("expected a quoted value");
            const std::size_t end = t_.find(q, i_ + 1);
            if (end == std::string::npos) fail("unterminated value");
            if (e.attrs.count(a)) fail("attribute " + a + " twice");
            e.attrs[a] = decode(t_.substr(i_ + 1, end - i_ - 1));
            i_ = end + 1;
        }
        for (;;) {
            const std::size_t lt = t_.find('<', i_);
            if (lt == std::string::npos) fail("unterminated element " + e.name);
            i_ = lt;
            if (starts("<!--")) {
                skipPast("-->");
            } else if (starts("</")) {
                i_ += 2;
                if (name() != e.name) fail("mismatched end tag of " + e.name);
                skipSpace();
                if (!starts(">")) fail("expected >");
                ++i_;
                return e;
            } else {
                e.children.push_back(element());
            }
        }
    }
    const std::string& t_;
    std::size_t i_ = 0;
};

inline std::string slurpFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/** Unpacks `fmu` into a fresh `dir` with CMake's tar (zip). */
inline void unpackFmu(const fs::path& fmu, const fs::path& dir) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string cmd = "cd '" + dir.string() + "' && '" + AMT_CMAKE_COMMAND + "' -E tar xf '" + fmu.string() + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("could not unpack " + fmu.string());
}

/** The FMU's functions from its binary. */
class Fmi2Library {
public:
    explicit Fmi2Library(const fs::path& so) {
        // NODELETE: a leak report names the frames of a library still loaded at exit.
        handle_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
        if (!handle_) throw std::runtime_error(std::string("dlopen: ") + dlerror());
#define AMT_FMI2_LOAD(f) f = reinterpret_cast<decltype(&::f)>(symbol(#f))
        AMT_FMI2_LOAD(fmi2GetVersion);
        AMT_FMI2_LOAD(fmi2Instantiate);
        AMT_FMI2_LOAD(fmi2FreeInstance);
        AMT_FMI2_LOAD(fmi2SetDebugLogging);
        AMT_FMI2_LOAD(fmi2SetupExperiment);
        AMT_FMI2_LOAD(fmi2EnterInitializationMode);
        AMT_FMI2_LOAD(fmi2ExitInitializationMode);
        AMT_FMI2_LOAD(fmi2Terminate);
        AMT_FMI2_LOAD(fmi2Reset);
        AMT_FMI2_LOAD(fmi2GetReal);
        AMT_FMI2_LOAD(fmi2GetInteger);
        AMT_FMI2_LOAD(fmi2GetString);
        AMT_FMI2_LOAD(fmi2SetReal);
        AMT_FMI2_LOAD(fmi2SetString);
        AMT_FMI2_LOAD(fmi2SetRealInputDerivatives);
        AMT_FMI2_LOAD(fmi2DoStep);
        AMT_FMI2_LOAD(fmi2GetFMUstate);
        AMT_FMI2_LOAD(fmi2SetFMUstate);
        AMT_FMI2_LOAD(fmi2FreeFMUstate);
#undef AMT_FMI2_LOAD
    }
    ~Fmi2Library() { dlclose(handle_); }
    Fmi2Library(const Fmi2Library&) = delete;
    Fmi2Library& operator=(const Fmi2Library&) = delete;
    void* symbol(const char* name) const {
        void* f = dlsym(handle_, name);
        if (!f) throw std::runtime_error(std::string("the FMU does not export ") + name);
        return f;
    }
    bool exports(const char* name) const { return dlsym(handle_, name) != nullptr; }

    decltype(&::fmi2GetVersion) fmi2GetVersion;
    decltype(&::fmi2Instantiate) fmi2Instantiate;
    decltype(&::fmi2FreeInstance) fmi2FreeInstance;
    decltype(&::fmi2SetDebugLogging) fmi2SetDebugLogging;
    decltype(&::fmi2SetupExperiment) fmi2SetupExperiment;
    decltype(&::fmi2EnterInitializationMode) fmi2EnterInitializationMode;
    decltype(&::fmi2ExitInitializationMode) fmi2ExitInitializationMode;
    decltype(&::fmi2Terminate) fmi2Terminate;
    decltype(&::fmi2Reset) fmi2Reset;
    decltype(&::fmi2GetReal) fmi2GetReal;
    decltype(&::fmi2GetInteger) fmi2GetInteger;
    decltype(&::fmi2GetString) fmi2GetString;
    decltype(&::fmi2SetReal) fmi2SetReal;
    decltype(&::fmi2SetString) fmi2SetString;
    decltype(&::fmi2SetRealInputDerivatives) fmi2SetRealInputDerivatives;
    decltype(&::fmi2DoStep) fmi2DoStep;
    decltype(&::fmi2GetFMUstate) fmi2GetFMUstate;
    decltype(&::fmi2SetFMUstate) fmi2SetFMUstate;
    decltype(&::fmi2FreeFMUstate) fmi2FreeFMUstate;

private:
    void* handle_ = nullptr;
};

/** A message the FMU logged. */
struct LogRecord {
    std::string instance;
    fmi2Status status;
    std::string category, message;
};

/** The unpacked FMU: its folder, description, variables by name and library. */
struct UnpackedFmu {
    fs::path dir;
    XmlElement md;
    std::map<std::string, const XmlElement*> vars;  // name -> ScalarVariable
    std::unique_ptr<Fmi2Library> lib;

    /** Unpacks into `into`; with `removeAtEnd` the folder goes with the object. */
    explicit UnpackedFmu(const fs::path& into, bool removeAtEnd = false) : dir(into), remove_(removeAtEnd) {
        unpackFmu(AMT_FMU_FILE, dir);
        md = XmlReader::parse(slurpFile(dir / "modelDescription.xml"));
        for (const XmlElement* v : md.first("ModelVariables")->all("ScalarVariable")) vars[v->attr("name")] = v;
        lib = std::make_unique<Fmi2Library>(dir / "binaries" / "linux64" / "amtsim_driveline.so");
    }
    fmi2ValueReference vr(const std::string& name) const {
        const auto it = vars.find(name);
        if (it == vars.end()) throw std::runtime_error("no variable " + name);
        return fmi2ValueReference(std::stoul(it->second->attr("valueReference")));
    }
    ~UnpackedFmu() {
        lib.reset();
        std::error_code ec;
        if (remove_) fs::remove_all(dir, ec);
    }
    UnpackedFmu(const UnpackedFmu&) = delete;
    UnpackedFmu& operator=(const UnpackedFmu&) = delete;
    std::string guid() const { return md.attr("guid"); }
    std::string resourceUri() const { return "file://" + (dir / "resources").string(); }

private:
    bool remove_ = false;
};

/** One instance with its log. */
class Fmi2Instance {
public:
    Fmi2Instance(const UnpackedFmu& fmu, const std::string& name, bool loggingOn = true, std::string guid = "")
        : fmu_(fmu), lib_(*fmu.lib) {
        callbacks_.logger = &Fmi2Instance::logger;
        callbacks_.componentEnvironment = &log;
        c = lib_.fmi2Instantiate(name.c_str(), fmi2CoSimulation, (guid.empty() ? fmu.guid() : guid).c_str(),
                                 fmu.resourceUri().c_str(), &callbacks_, fmi2False, loggingOn ? fmi2True : fmi2False);
    }
    ~Fmi2Instance() {
        if (c) lib_.fmi2FreeInstance(c);
    }
    Fmi2Instance(const Fmi2Instance&) = delete;
    Fmi2Instance& operator=(const Fmi2Instance&) = delete;

    /** Through fmi2ExitInitializationMode with `inputs` (name -> value) set. */
    fmi2Status initialize(const std::map<std::string, double>& inputs) {
        fmi2Status s = lib_.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
        if (s != fmi2OK) return s;
        for (const auto& [n, v] : inputs)
            if ((s = setReal(n, v)) != fmi2OK) return s;
        if ((s = lib_.fmi2EnterInitializationMode(c)) != fmi2OK) return s;
        return lib_.fmi2ExitInitializationMode(c);
    }
    fmi2Status setReal(const std::string& n, double v) {
        const fmi2ValueReference r = fmu_.vr(n);
        return lib_.fmi2SetReal(c, &r, 1, &v);
    }
    double real(const std::string& n) {
        const fmi2ValueReference r = fmu_.vr(n);
        double v = NAN;
        if (lib_.fmi2GetReal(c, &r, 1, &v) != fmi2OK) throw std::runtime_error("fmi2GetReal " + n + " failed");
        return v;
    }
    int integer(const std::string& n) {
        const fmi2ValueReference r = fmu_.vr(n);
        int v = 0;
        if (lib_.fmi2GetInteger(c, &r, 1, &v) != fmi2OK) throw std::runtime_error("fmi2GetInteger " + n + " failed");
        return v;
    }
    /** Whether a message of `category` containing `text` was logged. */
    bool logged(const std::string& category, const std::string& text) const {
        for (const LogRecord& r : log)
            if (r.category == category && r.message.find(text) != std::string::npos) return true;
        return false;
    }

    fmi2Component c = nullptr;
    std::vector<LogRecord> log;

private:
    static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                       fmi2String message, ...) {
        char buf[4096];
        va_list ap;
        va_start(ap, message);
        std::vsnprintf(buf, sizeof buf, message, ap);
        va_end(ap);
        static_cast<std::vector<LogRecord>*>(env)->push_back(
            {instance ? instance : "", status, category ? category : "", buf});
    }
    const UnpackedFmu& fmu_;
    const Fmi2Library& lib_;
    fmi2CallbackFunctions callbacks_{};
};

/** A run of the FMU on the default scenario's input tables. */
struct MasterRun {
    std::vector<double> time;
    std::map<std::string, std::vector<double>> values;  // every input and output at each communication point
    std::vector<LogRecord> log;
    fmi2Status status = fmi2OK;
};

inline const std::vector<std::string>& masterInputs() {
    static const std::vector<std::string> n = {"T_e", "p_cp", "i_1", "i_2", "T_w"};
    return n;
}

/** Steps the FMU over [0, duration] at steps h with the inputs of the default
scenario (examples/scenarios/upshift_1_2.yaml) set at each communication
point: held over the step, or with `slopes` ramped by their derivatives (the
tables are piecewise linear with breakpoints on the 1 ms grid, so a ramp over
the step is the table itself). Row k holds the inputs set at t_k (and their
slopes, "d<name>") and the outputs at t_k. */
inline MasterRun runDefaultInputs(const UnpackedFmu& fmu, double duration, double h, bool slopes = false) {
    const Scenario sc = Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2.yaml");
    auto u = [&sc](const std::string& n, double t) { return sc.hasInput(n) ? sc.input(n, t) : 0.0; };
    Fmi2Instance in(fmu, "fig8", true);
    MasterRun r;
    std::map<std::string, double> u0;
    for (const std::string& n : masterInputs()) u0[n] = u(n, 0);
    if ((r.status = in.initialize(u0)) != fmi2OK) return r.log = in.log, r;
    const long n = std::lround(duration / h);
    for (long k = 0; k <= n; ++k) {
        const double t = k * h;
        r.time.push_back(t);
        for (const std::string& name : masterInputs()) {
            const double du = slopes ? (u(name, t + h) - u(name, t)) / h : 0.0;
            in.setReal(name, u(name, t));
            const fmi2ValueReference vr = fmu.vr(name);
            const int order = 1;
            if (slopes) fmu.lib->fmi2SetRealInputDerivatives(in.c, &vr, 1, &order, &du);
            r.values[name].push_back(u(name, t));
            r.values["d" + name].push_back(du);
        }
        for (const XmlElement* v : fmu.md.first("ModelVariables")->all("ScalarVariable")) {
            if (v->attr("causality") != "output") continue;
            const std::string name = v->attr("name");
            r.values[name].push_back(v->first("Integer") ? double(in.integer(name)) : in.real(name));
        }
        if (k == n) break;
        if ((r.status = fmu.lib->fmi2DoStep(in.c, t, h, fmi2True)) != fmi2OK) break;
    }
    r.log = in.log;
    return r;
}

}  // namespace amt::testing
