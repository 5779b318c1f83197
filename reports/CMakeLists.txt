# dasr::reports — time series, figures (gnuplot) and tables made from runs.
add_library(dasr_reports STATIC gnuplot.cc paper_report.cc)
add_library(dasr::reports ALIAS dasr_reports)
target_include_directories(dasr_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dasr_reports PUBLIC dasr::engine PRIVATE fmt::fmt)
