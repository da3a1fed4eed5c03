/** @file
The FMI 2.0 co-simulation functions of amtsim_driveline.so over DrivelineFmu:
every call checks its component, catches everything at the C boundary and
turns a refusal into fmi2Error with its message logged (category
logStatusError), never a crash. Compiled into the FMU only (fmu/CMakeLists.txt). */
#include "fmu/fmi2.h"

#include "fmu/DrivelineFmu.h"
#include "fmu/ModelDescription.h"

#include <cstring>
#include <exception>
#include <memory>
#include <set>
#include <string>

namespace {

/** The component: the instance with what the master gave fmi2Instantiate. */
struct Component {
    std::string name;
    fmi2CallbackFunctions callbacks{};
    bool loggingOn = false;
    std::set<std::string> categories;  // enabled by fmi2SetDebugLogging; empty: all
    std::unique_ptr<amt::DrivelineFmu> fmu;
    std::string stringValue[16];  // fmi2GetString results, valid until the next call
    fmi2Status lastStatus = fmi2OK;
};

const char* const kCategories[] = {"logEvents", "logStatusWarning", "logStatusError", "logCalls"};

/** The message as a printf format that prints it as is. */
std::string asFormat(const std::string& m) {
    std::string f;
    for (const char c : m) {
        f += c;
        if (c == '%') f += '%';
    }
    return f;
}

void logTo(const fmi2CallbackFunctions* cb, const std::string& instance, fmi2Status status, const char* category,
           const std::string& message) {
    if (cb && cb->logger)
        cb->logger(cb->componentEnvironment, instance.c_str(), status, category, asFormat(message).c_str());
}

void log(Component* c, fmi2Status status, const char* category, const std::string& message) {
    // Errors always reach the master; the rest when logging is on and the category enabled.
    const bool always = status == fmi2Error || status == fmi2Fatal;
    if (!always && (!c->loggingOn || (!c->categories.empty() && !c->categories.count(category)))) return;
    logTo(&c->callbacks, c->name, status, category, message);
}

/** Runs `f` on the component, mapping every exception to a logged fmi2Error. */
template <class F>
fmi2Status guarded(fmi2Component comp, const char* call, F&& f) {
    if (!comp) return fmi2Error;
    auto* c = static_cast<Component*>(comp);
    try {
        f(*c);
        return c->lastStatus = fmi2OK;
    } catch (const std::exception& e) {
        log(c, fmi2Error, "logStatusError", std::string(call) + ": " + e.what());
    } catch (...) {
        log(c, fmi2Error, "logStatusError", std::string(call) + ": unknown error");
    }
    return c->lastStatus = fmi2Error;
}

/** @throws amt::FmuError for a null array of a call that has values */
void requireArrays(const void* vr, size_t nvr, const void* value) {
    if (nvr > 0 && (!vr || !value)) throw amt::FmuError("null value-reference or value array");
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return "default"; }
const char* fmi2GetVersion(void) { return "2.0"; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    const std::string name = instanceName ? instanceName : "";
    try {
        if (!instanceName || !*instanceName) {
            logTo(functions, name, fmi2Error, "logStatusError", "fmi2Instantiate: empty instanceName");
            return nullptr;
        }
        if (fmuType != fmi2CoSimulation) {
            logTo(functions, name, fmi2Error, "logStatusError",
                  "fmi2Instantiate: amtsim_driveline is a co-simulation FMU (fmuType fmi2CoSimulation)");
            return nullptr;
        }
        if (!fmuGUID || amt::fmuGuid() != fmuGUID) {
            logTo(functions, name, fmi2Error, "logStatusError",
                  std::string("fmi2Instantiate: GUID ") + (fmuGUID ? fmuGUID : "(null)") +
                      " does not match this binary's " + amt::fmuGuid());
            return nullptr;
        }
        // fmuResourceLocation is a URI: file:///path, file:/path or file://host/path.
        std::string res = fmuResourceLocation ? fmuResourceLocation : "";
        if (res.rfind("file://", 0) == 0) {
            res = res.substr(7);
            if (!res.empty() && res[0] != '/') res = res.substr(res.find('/'));  // a host name
        } else if (res.rfind("file:", 0) == 0) {
            res = res.substr(5);
        }
        std::string path;  // %XX escapes
        for (std::size_t i = 0; i < res.size(); ++i)
            if (res[i] == '%' && i + 2 < res.size()) {
                path += char(std::stoi(res.substr(i + 1, 2), nullptr, 16));
                i += 2;
            } else {
                path += res[i];
            }
        auto c = std::make_unique<Component>();
        c->name = name;
        if (functions) c->callbacks = *functions;
        c->loggingOn = loggingOn == fmi2True;
        Component* raw = c.get();
        c->fmu = std::make_unique<amt::DrivelineFmu>(
            path, [raw](const char* category, const std::string& m) { log(raw, fmi2OK, category, m); });
        (void)visible;
        return c.release();
    } catch (const std::exception& e) {
        logTo(functions, name, fmi2Error, "logStatusError", std::string("fmi2Instantiate: ") + e.what());
    } catch (...) {
        logTo(functions, name, fmi2Error, "logStatusError", "fmi2Instantiate: unknown error");
    }
    return nullptr;
}

void fmi2FreeInstance(fmi2Component c) { delete static_cast<Component*>(c); }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    return guarded(comp, "fmi2SetDebugLogging", [&](Component& c) {
        std::set<std::string> chosen;
        if (nCategories > 0 && !categories) throw amt::FmuError("null categories array");
        for (size_t i = 0; i < nCategories; ++i) {
            const std::string cat = categories[i] ? categories[i] : "";
            bool known = false;
            for (const char* k : kCategories) known = known || cat == k;
            if (!known)
                throw amt::FmuError("unknown log category '" + cat +
                                    "' (logEvents, logStatusWarning, logStatusError, logCalls)");
            chosen.insert(cat);
        }
        c.loggingOn = loggingOn == fmi2True;
        c.categories = chosen;
    });
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)stopTimeDefined;
    (void)stopTime;
    return guarded(comp, "fmi2SetupExperiment",
                   [&](Component& c) { c.fmu->setupExperiment(toleranceDefined == fmi2True, tolerance, startTime); });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    return guarded(comp, "fmi2EnterInitializationMode", [](Component& c) { c.fmu->enterInitializationMode(); });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    return guarded(comp, "fmi2ExitInitializationMode", [](Component& c) { c.fmu->exitInitializationMode(); });
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    return guarded(comp, "fmi2Terminate", [](Component& c) { c.fmu->terminate(); });
}

fmi2Status fmi2Reset(fmi2Component comp) {
    return guarded(comp, "fmi2Reset", [](Component& c) { c.fmu->reset(); });
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    return guarded(comp, "fmi2GetReal", [&](Component& c) {
        requireArrays(vr, nvr, value);
        for (size_t i = 0; i < nvr; ++i) value[i] = c.fmu->getReal(vr[i]);
    });
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    return guarded(comp, "fmi2GetInteger", [&](Component& c) {
        requireArrays(vr, nvr, value);
        for (size_t i = 0; i < nvr; ++i) value[i] = c.fmu->getInteger(vr[i]);
    });
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    return guarded(comp, "fmi2GetBoolean", [&](Component& c) {
        requireArrays(vr, nvr, value);
        if (nvr > 0) throw amt::FmuError("the FMU has no Boolean variables");
    });
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    return guarded(comp, "fmi2GetString", [&](Component& c) {
        requireArrays(vr, nvr, value);
        constexpr size_t kMax = sizeof(c.stringValue) / sizeof(c.stringValue[0]);
        if (nvr > kMax) throw amt::FmuError("at most 16 String variables a call");
        for (size_t i = 0; i < nvr; ++i) c.stringValue[i] = c.fmu->getString(vr[i]);
        for (size_t i = 0; i < nvr; ++i) value[i] = c.stringValue[i].c_str();
    });
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    return guarded(comp, "fmi2SetReal", [&](Component& c) {
        requireArrays(vr, nvr, value);
        for (size_t i = 0; i < nvr; ++i) c.fmu->setReal(vr[i], value[i]);
    });
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    return guarded(comp, "fmi2SetInteger", [&](Component& c) {
        requireArrays(vr, nvr, value);
        for (size_t i = 0; i < nvr; ++i) c.fmu->setInteger(vr[i], value[i]);
    });
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    return guarded(comp, "fmi2SetBoolean", [&](Component& c) {
        requireArrays(vr, nvr, value);
        if (nvr > 0) throw amt::FmuError("the FMU has no Boolean variables");
    });
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    return guarded(comp, "fmi2SetString", [&](Component& c) {
        requireArrays(vr, nvr, value);
        for (size_t i = 0; i < nvr; ++i) c.fmu->setString(vr[i], value[i] ? value[i] : "");
    });
}

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate* state) {
    return guarded(comp, "fmi2GetFMUstate", [&](Component& c) {
        if (!state) throw amt::FmuError("null FMUstate pointer");
        auto s = c.fmu->getState();
        if (*state) {  // the master passes a state to overwrite
            auto* old = static_cast<amt::DrivelineFmu::Snapshot*>(*state);
            if (!c.fmu->owns(*old)) throw amt::FmuError("the FMUstate to overwrite belongs to another instance");
            std::unique_ptr<amt::DrivelineFmu::Snapshot>{old}.reset();
        }
        *state = s.release();
    });
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    return guarded(comp, "fmi2SetFMUstate", [&](Component& c) {
        if (!state) throw amt::FmuError("null FMUstate");
        c.fmu->setState(*static_cast<const amt::DrivelineFmu::Snapshot*>(state));
    });
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate* state) {
    return guarded(comp, "fmi2FreeFMUstate", [&](Component& c) {
        if (!state || !*state) return;
        auto* s = static_cast<amt::DrivelineFmu::Snapshot*>(*state);
        if (!c.fmu->owns(*s)) throw amt::FmuError("the FMUstate belongs to another instance");
        std::unique_ptr<amt::DrivelineFmu::Snapshot>{s}.reset();
        *state = nullptr;
    });
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate, size_t*) {
    return guarded(comp, "fmi2SerializedFMUstateSize",
                   [](Component&) { throw amt::FmuError("canSerializeFMUstate is false"); });
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate, fmi2Byte[], size_t) {
    return guarded(comp, "fmi2SerializeFMUstate",
                   [](Component&) { throw amt::FmuError("canSerializeFMUstate is false"); });
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte[], size_t, fmi2FMUstate*) {
    return guarded(comp, "fmi2DeSerializeFMUstate",
                   [](Component&) { throw amt::FmuError("canSerializeFMUstate is false"); });
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference[], size_t,
                                        const fmi2ValueReference[], size_t, const fmi2Real[], fmi2Real[]) {
    return guarded(comp, "fmi2GetDirectionalDerivative",
                   [](Component&) { throw amt::FmuError("providesDirectionalDerivative is false"); });
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    return guarded(comp, "fmi2SetRealInputDerivatives", [&](Component& c) {
        requireArrays(vr, nvr, value);
        if (nvr > 0 && !order) throw amt::FmuError("null order array");
        for (size_t i = 0; i < nvr; ++i) c.fmu->setRealInputDerivative(vr[i], order[i], value[i]);
    });
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[]) {
    return guarded(comp, "fmi2GetRealOutputDerivatives",
                   [](Component&) { throw amt::FmuError("maxOutputDerivativeOrder is 0"); });
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    return guarded(comp, "fmi2DoStep",
                   [&](Component& c) { c.fmu->doStep(currentCommunicationPoint, communicationStepSize); });
}

fmi2Status fmi2CancelStep(fmi2Component comp) {
    return guarded(comp, "fmi2CancelStep",
                   [](Component&) { throw amt::FmuError("fmi2DoStep never returns fmi2Pending: nothing to cancel"); });
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status* value) {
    return guarded(comp, "fmi2GetStatus", [&](Component& c) {
        if (!value || s != fmi2DoStepStatus) throw amt::FmuError("only fmi2DoStepStatus, with a value pointer");
        *value = c.lastStatus;
    });
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real* value) {
    return guarded(comp, "fmi2GetRealStatus", [&](Component& c) {
        if (!value || s != fmi2LastSuccessfulTime) throw amt::FmuError("only fmi2LastSuccessfulTime, with a pointer");
        *value = c.fmu->time();
    });
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind, fmi2Integer*) {
    return guarded(comp, "fmi2GetIntegerStatus", [](Component&) { throw amt::FmuError("no Integer status"); });
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean* value) {
    return guarded(comp, "fmi2GetBooleanStatus", [&](Component& c) {
        if (!value || s != fmi2Terminated) throw amt::FmuError("only fmi2Terminated, with a pointer");
        *value = fmi2False;
    });
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind, fmi2String*) {
    return guarded(comp, "fmi2GetStringStatus", [](Component&) { throw amt::FmuError("no String status"); });
}

}  // extern "C"
