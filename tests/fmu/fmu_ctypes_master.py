"""A Python ctypes master of the driveline FMU (docs/fmu.md): unpacks the .fmu,
reads modelDescription.xml, loads the binary with ctypes and repeats the C++
master's run (fmu_master's CSV: the inputs and slopes it set at each 1 ms
communication point); every output must equal the C++ master's.

    fmu_ctypes_master.py FMU REFERENCE.csv WORKDIR
"""
import csv
import ctypes as C
import math
import os
import shutil
import sys
import xml.etree.ElementTree as ET
import zipfile

fmi2Component = C.c_void_p
fmi2Status = C.c_int
LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p)
STEP_FINISHED = C.CFUNCTYPE(None, C.c_void_p, C.c_int)


class Callbacks(C.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", C.c_void_p), ("freeMemory", C.c_void_p),
                ("stepFinished", STEP_FINISHED), ("componentEnvironment", C.c_void_p)]


def main(fmu, reference, work):
    shutil.rmtree(work, ignore_errors=True)
    zipfile.ZipFile(fmu).extractall(work)
    md = ET.parse(os.path.join(work, "modelDescription.xml")).getroot()
    variables = {v.get("name"): v for v in md.find("ModelVariables")}
    vr = {n: int(v.get("valueReference")) for n, v in variables.items()}
    ident = md.find("CoSimulation").get("modelIdentifier")
    lib = C.CDLL(os.path.join(work, "binaries", "linux64", ident + ".so"))
    lib.fmi2Instantiate.restype = fmi2Component
    lib.fmi2Instantiate.argtypes = [C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.POINTER(Callbacks), C.c_int, C.c_int]
    for f in ("fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2DoStep",
              "fmi2SetReal", "fmi2GetReal", "fmi2GetInteger", "fmi2SetRealInputDerivatives", "fmi2Terminate"):
        getattr(lib, f).restype = fmi2Status
    lib.fmi2SetupExperiment.argtypes = [fmi2Component, C.c_int, C.c_double, C.c_double, C.c_int, C.c_double]
    lib.fmi2EnterInitializationMode.argtypes = [fmi2Component]
    lib.fmi2ExitInitializationMode.argtypes = [fmi2Component]
    lib.fmi2Terminate.argtypes = [fmi2Component]
    lib.fmi2FreeInstance.argtypes = [fmi2Component]
    lib.fmi2DoStep.argtypes = [fmi2Component, C.c_double, C.c_double, C.c_int]
    VRS = C.POINTER(C.c_uint)
    lib.fmi2SetReal.argtypes = [fmi2Component, VRS, C.c_size_t, C.POINTER(C.c_double)]
    lib.fmi2GetReal.argtypes = [fmi2Component, VRS, C.c_size_t, C.POINTER(C.c_double)]
    lib.fmi2GetInteger.argtypes = [fmi2Component, VRS, C.c_size_t, C.POINTER(C.c_int)]
    lib.fmi2SetRealInputDerivatives.argtypes = [fmi2Component, VRS, C.c_size_t, C.POINTER(C.c_int),
                                                C.POINTER(C.c_double)]

    messages = []
    logger = LOGGER(lambda env, inst, status, cat, msg: messages.append((status, cat.decode(), msg.decode())))
    cb = Callbacks(logger, None, None, STEP_FINISHED(), None)
    uri = "file://" + os.path.abspath(os.path.join(work, "resources"))
    c = lib.fmi2Instantiate(b"python", 1, md.get("guid").encode(), uri.encode(), C.byref(cb), 0, 1)
    assert c, "fmi2Instantiate failed: %s" % messages

    def ok(status, what):
        assert status == 0, "%s returned %d: %s" % (what, status, messages[-1:] if messages else "")

    def set_real(name, value):
        ok(lib.fmi2SetReal(c, (C.c_uint * 1)(vr[name]), 1, (C.c_double * 1)(value)), "fmi2SetReal " + name)

    def get(name):
        if variables[name].find("Integer") is not None:
            v = (C.c_int * 1)()
            ok(lib.fmi2GetInteger(c, (C.c_uint * 1)(vr[name]), 1, v), "fmi2GetInteger " + name)
            return float(v[0])
        v = (C.c_double * 1)()
        ok(lib.fmi2GetReal(c, (C.c_uint * 1)(vr[name]), 1, v), "fmi2GetReal " + name)
        return v[0]

    rows = list(csv.DictReader(open(reference)))
    inputs = [n for n, v in variables.items() if v.get("causality") == "input"]
    outputs = [n for n, v in variables.items() if v.get("causality") == "output"]
    assert set(inputs) == {"T_e", "p_cp", "i_1", "i_2", "T_w"}, inputs
    ok(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment")
    for n in inputs:
        set_real(n, float(rows[0][n]))
    ok(lib.fmi2EnterInitializationMode(c), "fmi2EnterInitializationMode")
    ok(lib.fmi2ExitInitializationMode(c), "fmi2ExitInitializationMode")
    h = float(md.find("DefaultExperiment").get("stepSize"))  # the C++ master's step, 1 ms
    worst = 0.0
    for k, row in enumerate(rows):
        t = float(row["time"])
        for n in inputs:
            set_real(n, float(row[n]))
            ok(lib.fmi2SetRealInputDerivatives(c, (C.c_uint * 1)(vr[n]), 1, (C.c_int * 1)(1),
                                               (C.c_double * 1)(float(row["d" + n]))), "derivative " + n)
        for n in outputs:
            ref, got = float(row[n]), get(n)
            assert math.isfinite(got), (n, t, got)
            worst = max(worst, abs(got - ref) / (1.0 + abs(ref)))
            assert abs(got - ref) <= 1e-9 * (1.0 + abs(ref)), "%s at t = %g: %r here, %r in the C++ master" % (
                n, t, got, ref)
        if k + 1 < len(rows):
            ok(lib.fmi2DoStep(c, t, h, 1), "fmi2DoStep at %g" % t)
    ok(lib.fmi2Terminate(c), "fmi2Terminate")
    lib.fmi2FreeInstance(c)
    print("%d communication points, %d outputs: largest relative difference to the C++ master %.3g"
          % (len(rows), len(outputs), worst))


if __name__ == "__main__":
    main(*sys.argv[1:4])
