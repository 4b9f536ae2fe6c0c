# uabs_dist: ranks that exchange parameter vectors (docs/cluster.md "MPI"); core and Eigen
# only. With UABS_MPI, MpiGroup over OpenMPI (MPI::MPI_C, private: mpi.h stays inside).
add_library(uabs_dist STATIC group.cpp reduce.cpp)
target_link_libraries(uabs_dist PUBLIC uabs_core Eigen3::Eigen PRIVATE uabs_warnings)
if(UABS_MPI)
  target_sources(uabs_dist PRIVATE mpi_group.cpp)
  # The C API only: mpi.h in C++ would pull in the deprecated C++ bindings (libmpi_cxx).
  set_source_files_properties(mpi_group.cpp PROPERTIES COMPILE_DEFINITIONS "OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
  target_link_libraries(uabs_dist PRIVATE MPI::MPI_C)
  target_compile_definitions(uabs_dist PUBLIC UABS_HAVE_MPI=1)
else()
  target_compile_definitions(uabs_dist PUBLIC UABS_HAVE_MPI=0)
endif()
