# voxstore_cluster: the MPI world of the voxstore binary; the only code that includes <mpi.h>.
if(VOXSTORE_WITH_MPI)
  voxstore_library(voxstore_cluster launch_detection.cc mpi_communicator.cc mpi_session.cc)
  target_link_libraries(voxstore_cluster PRIVATE MPI::MPI_CXX)
else()
  voxstore_library(voxstore_cluster launch_detection.cc without_mpi.cc)
endif()
target_link_libraries(voxstore_cluster PUBLIC voxstore_storage)
