# dasr::analysis — rate identification (Ceres) and campaign statistics (Boost.Math).
add_library(dasr_analysis STATIC linear_fit.cc rate_fit.cc statistics.cc)
add_library(dasr::analysis ALIAS dasr_analysis)
target_include_directories(dasr_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dasr_analysis PRIVATE Boost::headers Ceres::ceres)
