# dasr::analysis — statistics (Boost.Math), rate identification (Ceres), line fits, and what they
# say about a campaign: its statistics, its identified rates, the early-stop rule the runner is handed,
# the verdict of its acceptance criteria.
add_library(dasr_analysis STATIC
  campaign_rates.cc
  campaign_statistics.cc
  early_stop.cc
  linear_fit.cc
  rate_fit.cc
  sequential.cc
  sobol_indices.cc
  statistics.cc
  verdict.cc)
add_library(dasr::analysis ALIAS dasr_analysis)
target_include_directories(dasr_analysis PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/dasr>)
target_link_libraries(dasr_analysis PUBLIC dasr::engine PRIVATE Boost::headers Ceres::ceres fmt::fmt nlohmann_json::nlohmann_json)
