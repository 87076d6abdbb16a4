# Validation reports (issue 4). Depends on the simulator library only (src <- reports);
# apps/ joins fit outputs and reports.
# cablefit_metrics: phase, amplitude, Sprague-Geers and Russell metrics (metrics.h).
add_library(cablefit_metrics metrics.cc extrema.cc uniform_signal.cc record_gaps.cc)
target_include_directories(cablefit_metrics PUBLIC ${CABLEFIT_SOURCE_DIR})
target_link_libraries(cablefit_metrics PUBLIC cablefit_sim)
# cablefit_handbook: handbook correlations and data/handbook.toml (handbook.h).
add_library(cablefit_handbook handbook.cc)
target_include_directories(cablefit_handbook PUBLIC ${CABLEFIT_SOURCE_DIR})
target_link_libraries(cablefit_handbook PUBLIC cablefit_sim PRIVATE cablefit_toml)
# cablefit_figures: line figures through PLplot's SVG device (figures.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
add_library(cablefit_figures figures.cc svg_compact.cc)
target_include_directories(cablefit_figures PUBLIC ${CABLEFIT_SOURCE_DIR})
target_link_libraries(cablefit_figures PUBLIC cablefit_sim PRIVATE PkgConfig::PLPLOT)
# cablefit_reports: the report's data, HTML / Markdown / JSON renderings (report.h), the
# Reynolds numbers of a run (reynolds.h) and the fitted-vs-handbook comparison with its Ct
# convention (handbook_comparison.h).
add_library(cablefit_reports report.cc report_json.cc report_overview.cc reynolds.cc handbook_comparison.cc verdict.cc)
target_include_directories(cablefit_reports PUBLIC ${CABLEFIT_SOURCE_DIR})
target_link_libraries(cablefit_reports PUBLIC cablefit_metrics cablefit_figures cablefit_handbook cablefit_sim
  PRIVATE nlohmann_json::nlohmann_json)
cablefit_cold_target(cablefit_metrics SANITIZED_O1)
cablefit_cold_target(cablefit_handbook)
cablefit_cold_target(cablefit_figures)
cablefit_cold_target(cablefit_reports)
# The verdicts' Monte Carlo and the SVG rewriting loop over whole histories (verdict tests
# 0.59 -> 1.04 s sanitized at -O0).
cablefit_sanitized_at_O1(verdict.cc svg_compact.cc)
