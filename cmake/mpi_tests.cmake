# The MPI tests (PHOTONMAP_MPI on), label "mpi": photonmap_mpi_tests runs on 2 and 3 ranks under
# mpirun (3 catches uneven splits); photonmap_mpi_fault_tests runs as one process and starts
# mpirun jobs of the CLI whose ranks fail. TIMEOUT bounds a hang.
set(PM_MPIRUN ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe --bind-to none)

add_executable(photonmap_mpi_tests tests/mpi_main.cpp tests/mpi_render_test.cpp)
target_compile_options(photonmap_mpi_tests PRIVATE -Wall -Wextra)
target_compile_definitions(photonmap_mpi_tests PRIVATE PM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(photonmap_mpi_tests PRIVATE pm GTest::gtest)
foreach(ranks 2 3)
  add_test(NAME mpi_render_np${ranks}
           COMMAND ${PM_MPIRUN} -np ${ranks} $<TARGET_FILE:photonmap_mpi_tests>)
  set_tests_properties(mpi_render_np${ranks} PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS 2)
endforeach()

add_executable(photonmap_mpi_fault_tests tests/mpi_fault_test.cpp)
target_compile_options(photonmap_mpi_fault_tests PRIVATE -Wall -Wextra)
target_compile_definitions(photonmap_mpi_fault_tests PRIVATE
  PM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PM_CLI_PATH="$<TARGET_FILE:photonmap>"
  PM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
target_link_libraries(photonmap_mpi_fault_tests PRIVATE pm GTest::gtest GTest::gtest_main)
add_dependencies(photonmap_mpi_fault_tests photonmap)
add_test(NAME mpi_faults COMMAND photonmap_mpi_fault_tests)
set_tests_properties(mpi_faults PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS 2)
