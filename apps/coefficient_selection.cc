// See coefficient_selection.h. The suggestion is the coefficient at the smallest
// case-insensitive edit distance (Levenshtein), offered when that distance is at most 2.
#include "apps/coefficient_selection.h"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "apps/command_line.h"

namespace cablefit::app {
namespace {

std::string Trimmed(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

int CaseInsensitiveEditDistance(std::string_view a, std::string_view b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      const int next = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = row[j];
      row[j] = next;
    }
  }
  return row[b.size()];
}

}  // namespace

int CoefficientIndex(const std::string& raw_name, const std::string& option) {
  const std::string name = Trimmed(raw_name);
  if (name.empty()) throw UsageError(option + ": an empty coefficient name (one of " + CoefficientNameList() + ")");
  int nearest = -1, nearest_distance = 3;
  for (int k = 0; k < kNumCoefficients; ++k) {
    if (name == kCoefficientNames[k]) return k;
    const int d = CaseInsensitiveEditDistance(name, kCoefficientNames[k]);
    if (d < nearest_distance) nearest = k, nearest_distance = d;
  }
  const std::string hint = nearest >= 0 ? std::string("; did you mean ") + kCoefficientNames[nearest] + "?" : "";
  throw UsageError(option + " " + name + ": unknown coefficient (one of " + CoefficientNameList() + ")" + hint);
}

std::array<bool, kNumCoefficients> SelectFreeCoefficients(const std::vector<std::string>& free,
                                                          const std::vector<std::string>& fix,
                                                          const std::array<bool, kNumCoefficients>& defaults) {
  std::array<bool, kNumCoefficients> named_free{}, named_fixed{};
  for (const std::string& name : free) named_free[CoefficientIndex(name, "--free")] = true;
  for (const std::string& name : fix) named_fixed[CoefficientIndex(name, "--fix")] = true;
  for (int k = 0; k < kNumCoefficients; ++k)
    if (named_free[k] && named_fixed[k])
      throw UsageError(std::string("--free and --fix both name ") + kCoefficientNames[k]);
  std::array<bool, kNumCoefficients> selected = free.empty() ? defaults : named_free;
  for (int k = 0; k < kNumCoefficients; ++k) selected[k] = selected[k] && !named_fixed[k];
  return selected;
}

}  // namespace cablefit::app
