# dasr::reports — draws and writes what people read: figures (gnuplot), the campaign report (HTML,
# Markdown, SVG) from dasr::analysis's results, and the paper comparison.
add_library(dasr_reports STATIC
  campaign_report.cc
  escape.cc
  failure_analysis.cc
  failure_pages.cc
  gnuplot.cc
  paper_report.cc
  report_data.cc
  report_figures.cc
  report_numbers.cc
  report_pages.cc
  search_section.cc
  subset_section.cc)
add_library(dasr::reports ALIAS dasr_reports)
target_include_directories(dasr_reports PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/dasr>)
target_link_libraries(dasr_reports PUBLIC dasr::analysis dasr::engine PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
