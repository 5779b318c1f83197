# dasr::reports — what people read: figures (gnuplot), the paper comparison, and the campaign
# report (statistics, rate identification, HTML and Markdown).
add_library(dasr_reports STATIC
  campaign_rates.cc
  campaign_report.cc
  campaign_statistics.cc
  escape.cc
  gnuplot.cc
  paper_report.cc
  report_data.cc
  report_figures.cc
  report_pages.cc)
add_library(dasr::reports ALIAS dasr_reports)
target_include_directories(dasr_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dasr_reports PUBLIC dasr::engine dasr::analysis PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
