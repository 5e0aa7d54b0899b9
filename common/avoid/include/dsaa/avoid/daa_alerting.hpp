// Batch alerting over a DAIDALUS encounter file: the engine of the `dsaa-daa` tool. At every
// own-ship time step of the file, every intruder with a sample at that time (interpolated when
// the times differ) is assessed; the rows follow DAIDALUS's alerting quantities.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "dsaa/avoid/threat.hpp"
#include "dsaa/daa/daa_file.hpp"

namespace dsaa::avoid {

struct AlertRow {
  double time_s = 0;
  std::string ownship, intruder;
  ThreatAssessment a;
};

/// How geodetic positions become the local frame: DAIDALUS's spherical-earth ENU projection
/// (ENUProjection.java, R = 6,366,707 m; the default, as DAIDALUS) or the WGS-84 tangent plane.
enum class Projection { kDaidalusSpherical, kWgs84Tangent };
/// "daidalus" / "wgs84"; parse returns false on anything else.
bool parse_projection(const std::string& s, Projection& p);

/// Relative state of aircraft `intruder` to the own-ship (aircraft[0]) at time t, in the NED
/// frame at the own-ship position, with the own-ship altitude and, when the file has std
/// columns, both aircraft's SUM data. Empty when either has no sample covering t.
std::optional<RelativeState> relative_state_at(
    const daa::DaaFile& f, size_t intruder, double t,
    Projection projection = Projection::kDaidalusSpherical);

/// Runs the alerting at every own-ship time step. `alerter` "" = the configuration's default.
std::vector<AlertRow> run_alerting(const daa::DaaFile& f, const DaidalusConfig& cfg,
                                   const std::string& alerter = "",
                                   Projection projection = Projection::kDaidalusSpherical);

/// The CSV header of the issue, verbatim.
extern const char* const kAlertCsvHeader;
/// Writes header + rows; empty fields for "none" (time to violation, diverging taumod).
void write_alert_csv(std::ostream& out, const std::vector<AlertRow>& rows);

/// Per-intruder summary of a run (for logs and docs).
struct EncounterSummary {
  std::string intruder;
  int max_alert_level = 0;
  double first_alert_time_s[4] = {-1, -1, -1, -1};  // by level 1..3 ([0] unused), -1 = never
  double min_range_m = 0;        // minimum 3-D distance over the file
  double min_hsep_m = 0;         // minimum horizontal separation
  double vsep_at_min_hsep_m = 0; // vertical separation at that time
  double time_of_min_hsep_s = 0;
  bool nmac = false;             // hsep < horizontal_nmac and vsep < vertical_nmac at once
};
std::vector<EncounterSummary> summarise(const std::vector<AlertRow>& rows,
                                        const AlertingParameters& p);

}  // namespace dsaa::avoid
