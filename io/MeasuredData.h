/** @file
MeasuredData: a test-rig or vehicle record — the data file that
`amtsim simulate --inputs`, `amtsim diagnose` and `amtsim identify` read, and
`amtsim synth` writes.

Format: a CSV file in the trace format of io/TraceCsv.h (header
`time,<channels>`, MODEL.md §9 channel names, strictly increasing time, finite
numbers) plus an optional YAML sidecar with the same stem and the extension
`.meta.yaml` (`run17.csv` → `run17.meta.yaml`) giving each channel's unit and
sensor noise:

    source: "vehicle A, 1->2 upshift, run 17"   # free text (optional)
    sample_time: 0.005                           # s, nominal sampling (optional)
    time_unit: s                                 # s (default) or ms (optional)
    channels:                                    # any subset of the file's channels
      omega_e: {unit: rpm, sigma: 3}             # sigma in the channel's unit
      x_p:     {unit: mm,  sigma: 0.02}
      p_cp:    {unit: bar, hold: true}            # zero-order hold (see below)

`hold: true` marks a channel whose value holds from its sample to the next
(zero-order hold: a sampled controller's command logged at every one of its
samples, as `amtsim synth` writes a closed-loop record); a replay holds it too
instead of interpolating. Default false: linear between samples.

`amtsim simulate` writes one beside its trace (`trace.meta.yaml`: each
numeric channel's SI unit, the output step, no σ), so a simulated trace reads
back as a record.

Without a sidecar (or for a channel it does not list) values are SI (the unit
of signalUnit()) and σ is unknown (0). Accepted units per quantity: time s,
ms; angular speed rad/s, rpm; torque N·m (also Nm, N*m); pressure Pa, kPa,
MPa, bar; position m, mm, um; speed m/s, mm/s; flow m^3/s (m³/s), l/min,
cm^3/s; current A, mA; force N, kN. Values are converted to SI on reading.

Rules (each violation is an InputError `FILE:LINE: FIELD: RULE`, one line):
the CSV rules of TraceCsv; every channel is a MODEL.md §9 name; a sidecar
channel must be in the CSV; a unit must be one of the above for that
channel's quantity; σ finite and ≥ 0; hold true or false; no unknown sidecar keys. */
#pragma once

#include "io/TraceCsv.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace amt {

/** One measured channel, in SI. */
struct MeasuredChannel {
    std::string name;
    std::string fileUnit;             ///< unit the file used ("" = SI)
    double sigma = 0;                 ///< sensor noise standard deviation [SI]; 0 if unknown
    bool discrete = false;            ///< gear_state / clutch_state (level indices, see TraceColumn)
    std::vector<double> values;       ///< [SI], one per sample
    std::vector<std::string> levels;  ///< discrete: state names
    /** Zero-order hold: each sample's value holds until the next sample (a
    sampled controller's command logged at its samples); else the channel is
    linear between samples. Sidecar `hold: true`. */
    bool held = false;
};

/** One channel of a sidecar: its unit and, when known, its σ in that unit. */
struct SidecarChannel {
    std::string name, unit;
    std::optional<double> sigma;
    bool hold = false;
};

/** Sidecar YAML text in the format above (source and sample_time when given,
then each channel's {unit, sigma, hold}): what MeasuredData::readFile reads beside
a CSV, written for a record (MeasuredData::toSidecar) or a simulated trace. */
std::string sidecarYaml(const std::vector<SidecarChannel>& channels, const std::string& source = "",
                        std::optional<double> sampleTime = {});

class MeasuredData {
public:
    /** Reads `csvPath` and, if present, its `.meta.yaml` sidecar. @throws InputError */
    static MeasuredData readFile(const std::string& csvPath);
    /** From memory: `sidecar` may be empty (none). `origin` names the CSV in messages. */
    static MeasuredData readString(const std::string& csv, const std::string& origin, const std::string& sidecar = "",
                                   const std::string& sidecarOrigin = "");

    /** The sidecar path of a data file: same stem, extension .meta.yaml. */
    static std::string sidecarPath(const std::string& csvPath);
    /** MODEL.md §9 channel names a data file may hold. */
    static const std::vector<std::string>& knownChannels();
    /** The channels that drive the model in replay: T_e, T_w, p_cp, i_1, i_2. */
    static const std::vector<std::string>& inputChannels();
    /** True if `name` is one of inputChannels(). */
    static bool isInputChannel(const std::string& name);
    /** Units accepted for `channel` (the SI one first). */
    static std::vector<std::string> acceptedUnits(const std::string& channel);

    const std::string& origin() const { return origin_; }
    const std::string& source() const { return source_; }
    std::optional<double> getSampleTime() const { return sampleTime_; }
    const std::vector<double>& time() const { return time_; }
    std::size_t numSamples() const { return time_.size(); }
    const std::vector<MeasuredChannel>& channels() const { return channels_; }
    bool has(const std::string& name) const { return find(name) != nullptr; }
    /** @throws InputError naming the file and the missing channel */
    const MeasuredChannel& channel(const std::string& name) const;
    const MeasuredChannel* find(const std::string& name) const;

    /** Builds a record from SI samples (e.g. synth). Channels must be known names. */
    MeasuredData(std::string origin, std::vector<double> time, std::vector<MeasuredChannel> channels,
                 std::string source = "", std::optional<double> sampleTime = {});
    /** CSV text in SI with `digits` significant digits. */
    std::string toCsv(int digits = 10) const;
    /** Sidecar YAML text (units SI, σ in SI, source, sample_time). */
    std::string toSidecar() const;
    /** Writes the CSV and its sidecar atomically (both, or an error and neither new). */
    void writeFiles(const std::string& csvPath) const;
    /** The CSV as a TraceTable (SI) for plotting. */
    TraceTable toTraceTable() const;

private:
    MeasuredData() = default;
    /** The checked CSV `t` plus its sidecar text (may be empty). */
    static MeasuredData fromTable(const TraceTable& t, const std::string& sidecar, const std::string& sidecarOrigin);
    std::string origin_, source_;
    std::optional<double> sampleTime_;
    std::vector<double> time_;
    std::vector<MeasuredChannel> channels_;
};

}  // namespace amt
