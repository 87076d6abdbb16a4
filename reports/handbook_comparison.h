// A fitted coefficient beside its handbook values (data/handbook.toml, reports/handbook.h):
// each entry for the coefficient evaluated where the fitted run was, correlations at the
// run's typical Reynolds number (the 50th percentile of reports/reynolds.h: the sphere's
// for CD, the cable's normal flow for Cn), constants and ranges as they stand. Ct in
// cablefit's convention, per unit surface (0.5 rho Ct pi d |u_t| u_t): an entry given per
// diameter (0.5 rho Ct d |u_t| u_t) is divided by pi, and says so in its source; a Cm in
// the case's added-mass area (CableConventions).
#pragma once

#include <string>
#include <vector>

#include "reports/handbook.h"
#include "reports/report.h"
#include "reports/reynolds.h"

namespace cablefit {

// Empty for a name that is not one of Cn, Ct, Cm, CD, CLm (e.g. a time shift). A cable
// coefficient is compared with the entries of the cable's construction only (a chain's
// drag is not a cylinder's), and a Cm entry on another area than the case's is converted:
// the added mass Cm rho A is the same, so Cm_case = Cm_entry A_entry / A_case.
std::vector<HandbookComparison> CompareWithHandbook(const Handbook& handbook, const std::string& coefficient,
                                                    const std::vector<ReynoldsRange>& reynolds,
                                                    const CableConventions& cable);

}  // namespace cablefit
