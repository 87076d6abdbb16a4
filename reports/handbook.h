// Handbook hydrodynamic coefficients at a Reynolds number Re = |u| d / nu, and the
// data/handbook.toml file that lists them with a citation for each
// (../shared/docs/handbook.md):
//   sphere CD(Re):   Schiller-Naumann 24/Re (1 + 0.15 Re^0.687), 0.44 above Re = 1000;
//                    Clift-Gauvin 24/Re (1 + 0.15 Re^0.687) + 0.42 / (1 + 4.25e4 Re^-1.16);
//                    Morrison (2013) 24/Re + 2.6 (Re/5)/(1 + (Re/5)^1.52)
//                      + 0.411 (Re/2.63e5)^-7.94 / (1 + (Re/2.63e5)^-8) + 0.25 (Re/1e6)/(1 + Re/1e6);
//   cylinder Cn(Re): White 1 + 10 Re^(-2/3) (1 < Re < 2e5);
//   Ct: a range (skin friction, surface-area convention 0.5 rho Ct pi d |u_t| u_t);
//   Cm: constants (cylinder 1.0, sphere 0.5; DNV-RP-C205);
//   the paper's constants (Cn 1.35, Ct 0.01, Cm 1.0 / 0.5, CD 0.5).
// Data stay double; no simulator, no I/O beyond reading the TOML file.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace cablefit {

// Correlations. Each throws InputError naming itself and Re when Re is not finite, not
// positive, or outside its stated range.
double SphereDragSchillerNaumann(double reynolds);
double SphereDragCliftGauvin(double reynolds);
double SphereDragMorrison(double reynolds);
double CylinderNormalDragWhite(double reynolds);

// Which coefficient an entry gives.
enum class HandbookCoefficient { kCn, kCt, kCm, kCD, kCLm };

// One entry of data/handbook.toml.
struct HandbookEntry {
  std::string id;           // e.g. "clift_gauvin"
  HandbookCoefficient coefficient = HandbookCoefficient::kCn;
  std::string body;         // "sphere" or "cable"
  std::string name;         // for people: "Clift-Gauvin correlation"
  std::string citation;     // full reference, required
  // Either a correlation (kind "correlation": correlation id one of "schiller_naumann",
  // "clift_gauvin", "morrison", "white_cylinder") valid on [re_min, re_max], or a
  // constant (kind "constant": value), or a range (kind "range": low, high).
  std::string kind;
  std::string correlation;
  double re_min = 0.0, re_max = 0.0;
  double value = 0.0;
  double low = 0.0, high = 0.0;
  std::string convention;  // Ct: "surface_area" (per pi d) or "diameter"; else empty
  // Cable entries: the construction they hold for (src/enum_names.h, "round" by default);
  // a case's cable is compared only with entries of its own construction.
  std::string construction;
  // Cm entries: the area Cm refers to, "displaced" (by default) or "diameter" (the disc of
  // the hydrodynamic diameter); converted to the case's own convention for the comparison.
  std::string added_mass_area;
  // Cable entries found for one test cable (the paper's nylon or rubber line): its
  // hydrodynamic diameter, m; a case's cable is compared with it only within 1% of that
  // diameter. NaN (not given): every cable of its construction.
  double cable_diameter_m = std::numeric_limits<double>::quiet_NaN();
  std::string note;        // optional
};

struct Handbook {
  std::string path;
  double kinematic_viscosity_m2_s = 1.0e-6;  // [water] of the file, with its temperature
  double water_temperature_C = 20.0;
  std::vector<HandbookEntry> entries;
};

// Reads and validates the file (toml++): unknown keys, missing citation, an unknown
// coefficient, body, kind or correlation id, re_min >= re_max, low > high, non-finite or
// negative values are InputErrors naming the file, line and key.
Handbook ReadHandbook(const std::string& path);

// The value an entry gives at Re (correlation: evaluated, clamped to its range and
// flagged; constant: its value; range: its midpoint, with low/high in the entry).
struct HandbookValue {
  const HandbookEntry* entry = nullptr;
  double reynolds = 0.0;
  double value = 0.0;
  bool outside_range = false;  // Re outside the correlation's range: evaluated at the nearer end
};
HandbookValue EvaluateEntry(const HandbookEntry& entry, double reynolds);

// Entries for one coefficient, in file order.
std::vector<const HandbookEntry*> EntriesFor(const Handbook& handbook, HandbookCoefficient coefficient);

const char* HandbookCoefficientName(HandbookCoefficient c);  // "Cn", "Ct", ...

}  // namespace cablefit
