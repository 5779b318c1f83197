# dasr::analysis — campaign statistics (Boost.Math); rate identification with Ceres follows (issue 6).
add_library(dasr_analysis STATIC statistics.cc)
add_library(dasr::analysis ALIAS dasr_analysis)
target_include_directories(dasr_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dasr_analysis PRIVATE Boost::headers)
