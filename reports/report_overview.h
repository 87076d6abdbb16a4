// The report's overview, first on its page: every history's key errors (phase lag, peak
// error, RMS error as a share of its amplitude reference and against the data's sigma,
// signal-to-noise) with its verdict against the report's tolerance (reports/verdict.h), and
// every fitted coefficient beside its start (the case file's value) and its handbook range
// (data/handbook.toml's entries for this cable or sphere only).
#pragma once

#include <ostream>
#include <string>

#include "reports/report.h"

namespace cablefit {

// The lowest and highest of a coefficient's evaluated handbook values (a range entry's
// bounds); false where none was evaluated.
bool HandbookRange(const CoefficientRow& c, double* low, double* high);

// Where the fitted value stands against its handbook range: "consistent" where its 95%
// interval (the autocorrelation-allowing one where given; the value alone where there is
// no interval) meets the range, else "above" or "below"; "" without a handbook range or
// for a coefficient the data did not determine.
std::string HandbookRelation(const CoefficientRow& c);

// The model the overview judges in each history: the fitted one, or in a prediction the
// predicted one ("fitted" or "predicted").
const char* JudgedModel(const ExperimentReport& e);

void HtmlOverview(std::ostream& o, const Report& r);
void MarkdownOverview(std::ostream& o, const Report& r);

}  // namespace cablefit
