# cmake --install <build> --prefix P: the dasr program (P/bin), the libraries (P/lib), the headers
# (P/include/dasr/, as the code includes them: "campaign/campaign.h", "analysis/statistics.h") and
# a package configuration (P/lib/cmake/dasr) for find_package(dasr).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(DASR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dasr)

set_target_properties(dasr_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(dasr_analysis PROPERTIES EXPORT_NAME analysis)
set_target_properties(dasr_reports PROPERTIES EXPORT_NAME reports)
set_target_properties(dasr_cluster PROPERTIES EXPORT_NAME cluster)
set_target_properties(dasr_cli PROPERTIES EXPORT_NAME cli)
set_target_properties(dasr_cli_support PROPERTIES EXPORT_NAME cli_support)
# dasr::cli (dasr::Main) runs campaigns under mpirun too, so it links dasr::cluster and Open MPI.
install(TARGETS dasr_engine dasr_analysis dasr_reports dasr_cluster dasr_cli_support dasr_cli dasr EXPORT dasrTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dasr FILES_MATCHING PATTERN "*.h")
foreach(folder analysis reports cluster cli)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dasr FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/include/common/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dasr/common)

install(EXPORT dasrTargets NAMESPACE dasr:: DESTINATION ${DASR_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dasrConfig.cmake.in ${PROJECT_BINARY_DIR}/dasrConfig.cmake
                              INSTALL_DESTINATION ${DASR_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dasrConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dasrConfig.cmake ${PROJECT_BINARY_DIR}/dasrConfigVersion.cmake
        DESTINATION ${DASR_INSTALL_CMAKEDIR})
