# dasr::cluster — campaigns across machines with Open MPI (mpirun / srun).
add_library(dasr_cluster STATIC mpi_campaign.cc mpi_falsify.cc mpi_subset.cc wire.cc)
add_library(dasr::cluster ALIAS dasr_cluster)
target_include_directories(dasr_cluster PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/dasr>)
target_link_libraries(dasr_cluster PUBLIC dasr::engine PRIVATE MPI::MPI_CXX TBB::tbb)
