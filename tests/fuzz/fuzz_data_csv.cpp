// Fuzz target: measured-data CSV with its .meta.yaml sidecar
// (io/MeasuredData) and the trace CSV reader behind `amtsim plot`
// (io/TraceCsv). The input is the CSV, optionally followed by a line
// "--- sidecar ---" and the sidecar text. Accepted → strictly increasing
// finite time, one finite value per sample in every channel, non-negative
// noise levels, and the record's own CSV reads back to the same samples.
#include "FuzzSupport.h"
#include "io/MeasuredData.h"
#include "io/TraceCsv.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace amt;
    const std::string all(reinterpret_cast<const char*>(data), size);
    const std::string marker = "--- sidecar ---\n";
    const std::size_t cut = all.find(marker);
    const std::string csv = all.substr(0, cut);
    const std::string sidecar = cut == std::string::npos ? "" : all.substr(cut + marker.size());
    const std::string origin = "fuzz.csv", sideOrigin = "fuzz.meta.yaml";

    try {
        const TraceTable t = TraceTable::readString(csv, origin);
        for (std::size_t k = 1; k < t.numRows(); ++k)
            fuzz::require(t.time()[k] > t.time()[k - 1], "trace: non-increasing time accepted");
    } catch (const InputError& e) {
        fuzz::checkRejection(e, {origin});
    }

    try {
        const MeasuredData d = MeasuredData::readString(csv, origin, sidecar, sideOrigin);
        const auto& t = d.time();
        fuzz::require(!t.empty(), "data: no samples accepted");
        for (std::size_t k = 0; k < t.size(); ++k) {
            fuzz::require(std::isfinite(t[k]), "data: non-finite time accepted");
            if (k > 0) fuzz::require(t[k] > t[k - 1], "data: non-increasing time accepted");
        }
        for (const MeasuredChannel& c : d.channels()) {
            fuzz::require(c.values.size() == t.size(), "data: channel length differs: " + c.name);
            fuzz::require(std::isfinite(c.sigma) && c.sigma >= 0, "data: bad sigma accepted: " + c.name);
            for (double v : c.values) fuzz::require(std::isfinite(v), "data: non-finite value accepted: " + c.name);
        }
        const MeasuredData back = MeasuredData::readString(d.toCsv(17), "back.csv", d.toSidecar(), "back.meta.yaml");
        fuzz::require(back.time() == d.time(), "data: own CSV reads back different times");
        fuzz::require(back.channels().size() == d.channels().size(), "data: own CSV reads back other channels");
    } catch (const InputError& e) {
        if (e.file() == "back.csv" || e.file() == "back.meta.yaml")
            fuzz::fail(std::string("data: own CSV does not read back: ") + e.what());
        fuzz::checkRejection(e, {origin, sideOrigin});
    }
    return 0;
}
