# cablefit_campaign: campaigns of many independent tasks (fits, bootstrap replicates,
# predictions, sweeps), planned into a directory, run one task per process (a Slurm job
# array, GNU parallel or a loop), and merged (docs/campaigns.md); the report's figures are
# reports/'s (PLplot).
add_library(cablefit_campaign campaign_spec.cc campaign_plan.cc campaign_task.cc campaign_merge.cc)
target_include_directories(cablefit_campaign PUBLIC ${CABLEFIT_SOURCE_DIR})
target_link_libraries(cablefit_campaign PUBLIC cablefit_fit cablefit_sim PRIVATE cablefit_figures cablefit_toml nlohmann_json::nlohmann_json)
cablefit_cold_target(cablefit_campaign)
