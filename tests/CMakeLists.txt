find_package(GTest REQUIRED)
include(GoogleTest)

function(talus_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE talus_lib GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Tests compare counts with fractions freely: no -Wconversion there.
  target_compile_options(${name} PRIVATE ${TALUS_WARNINGS} -Wno-conversion)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()

talus_test(unit_tests
  unit/test_mixing.cpp
  unit/test_wall_shapes.cpp
  unit/test_mesh.cpp
  unit/test_history.cpp
  unit/test_pair_forces.cpp
  unit/test_neighbor.cpp
  unit/test_integrate.cpp
  unit/test_case_file.cpp
  unit/test_chute_geometry.cpp
  unit/test_fill_and_bins.cpp
  unit/test_chute_case.cpp
  unit/test_sweep.cpp
  unit/test_lammps_dump.cpp
  unit/test_checkpoint.cpp
  unit/test_observers.cpp
  unit/test_periodic_chute.cpp
  unit/test_fields.cpp
  unit/test_statistics.cpp
  unit/test_insert.cpp
)
# Runs split over ranks, under mpirun on 2 and 3 ranks (more ranks than cores: --oversubscribe;
# as root Open MPI needs the two ALLOW variables).
# Tests that start ranks: one thread each, mpirun allowed as root, and, in a sanitizer build,
# no leak report (Open MPI keeps allocations until the process ends).
set(TALUS_RANKS_ENV
    "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;ASAN_OPTIONS=detect_leaks=0")
if(TALUS_WITH_MPI)
  add_executable(mpi_tests mpi/test_split.cpp)
  target_link_libraries(mpi_tests PRIVATE talus_lib GTest::gtest)
  target_include_directories(mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(mpi_tests PRIVATE ${TALUS_WARNINGS} -Wno-conversion)
  foreach(ranks 2 3)
    add_test(NAME mpi.split_on_${ranks}_ranks
      COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${ranks}
              $<TARGET_FILE:mpi_tests>)
    set_tests_properties(mpi.split_on_${ranks}_ranks PROPERTIES PROCESSORS 2
      ENVIRONMENT "${TALUS_RANKS_ENV}")
  endforeach()
endif()

talus_test(physics_tests
  physics/test_normal_impact.cpp
  physics/test_oblique_impact.cpp
  physics/test_hooke.cpp
  physics/test_energy.cpp
  physics/test_rolling.cpp
  physics/test_mesh_walls.cpp
  physics/test_moving_walls.cpp
  physics/test_determinism.cpp
  physics/test_run_checks.cpp
)

# The command line, the examples and the files a run writes, as a user meets them.
set(TALUS_BIN $<TARGET_FILE:talus>)
set(PY /usr/bin/python3)
add_test(NAME cli.vtk_read_by_vtk
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_vtk_output.py ${TALUS_BIN}
          ${PROJECT_SOURCE_DIR}/examples/drop.toml ${CMAKE_CURRENT_BINARY_DIR}/vtk_out)
add_test(NAME cli.examples_run
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_examples.py ${TALUS_BIN}
          ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_BINARY_DIR}/examples_out)
add_test(NAME cli.bad_input_exit_codes
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_cli_errors.py ${TALUS_BIN}
          ${CMAKE_CURRENT_BINARY_DIR}/cli_errors)
add_test(NAME cli.bad_inputs_refused
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_bad_inputs.py ${TALUS_BIN}
          ${CMAKE_CURRENT_BINARY_DIR}/bad_inputs)
add_test(NAME cli.output_folder_and_disk_faults
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_output_folder.py ${TALUS_BIN}
          ${CMAKE_CURRENT_BINARY_DIR}/output_folder)
add_test(NAME cli.tiny_chute_end_to_end
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_chute_run.py ${TALUS_BIN}
          ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-chute.toml ${CMAKE_CURRENT_BINARY_DIR}/tiny_chute)
add_test(NAME cli.periodic_chute
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_periodic_chute.py ${TALUS_BIN}
          ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-periodic.toml ${CMAKE_CURRENT_BINARY_DIR}/periodic_chute)
add_test(NAME cli.sweep_resume_and_failure
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_sweep.py ${TALUS_BIN} ${CMAKE_CURRENT_BINARY_DIR}/sweep)
add_test(NAME cli.sweep_on_a_cluster
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_sweep_cluster.py ${TALUS_BIN}
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_cluster)
# Runs split over ranks against one process: the dam break and an inflow (five seeds on one
# process) on 2 and 3 ranks within the seeds' scatter, resumed across rank counts; fields of
# an incline on 2 ranks; a pour into an outlet through sensors, with VTK snapshots and a
# trajectory, on 2 and 3 ranks and resumed from 2 on 3 (a minute and a half; five minutes
# under the sanitizers).
if(TALUS_WITH_MPI)
  add_test(NAME mpi.split_runs_on_1_2_3_ranks
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_split_runs.py ${TALUS_BIN}
            ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-chute.toml
            ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-inflow.toml ${CMAKE_CURRENT_BINARY_DIR}/split_runs)
  set_tests_properties(mpi.split_runs_on_1_2_3_ranks PROPERTIES PROCESSORS 2
    ENVIRONMENT "${TALUS_RANKS_ENV}")
endif()
add_test(NAME cli.plot_synthetic_sweep
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_sweep_plot.py ${TALUS_BIN}
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_plot)
add_test(NAME cli.signals_stop_cleanly
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_signals.py ${TALUS_BIN} ${CMAKE_CURRENT_BINARY_DIR}/signals)
add_test(NAME docs.chute_factors_report
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_chute_factors_report.py ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/chute_factors_report)
# Under the sanitizers (ten times slower) the resume test takes the small chute.
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(TALUS_RESUME_SIZE --small)
endif()
# physics.NAME: tests/regression/SCRIPT TALUS SOURCE_DIR WORKDIR, on one OpenMP thread.
function(physics_check name script)
  add_test(NAME physics.${name}
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/${script} ${TALUS_BIN}
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(physics.${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()

# The README's demo output, from the demo itself (a minute's run: not under the sanitizers).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME docs.readme_demo_output
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_readme_demo.py ${TALUS_BIN}
            ${PROJECT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_BINARY_DIR}/readme_demo)
  set_tests_properties(docs.readme_demo_output PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  # Dense incline flow against the literature: seconds of flow (tens of seconds of run).
  # A rotating drum segregates radially: 1.5 turns of a small drum (half a minute).
  physics_check(rotating_drum check_rotating_drum.py)
  # A chute of an STL half pipe against the analytic one (a quarter of a minute).
  physics_check(stl_chute check_stl_chute.py)
  # A silo and an STL hopper discharge at Beverloo's rate; a poured stream is accounted for and
  # resumes bit for bit (a minute and a half).
  physics_check(silo_hopper_beverloo check_silo.py)
  # A chute filled and fed with a lognormal size distribution, phi below a cut size (half a
  # minute).
  physics_check(psd_chute check_psd_chute.py)
  # A poured heap holds its small beads near the pouring point (half a minute).
  physics_check(heap_segregation check_heap.py)
  # A shaken bed lifts its large bead at Gamma = 3 and not at 0.6 (a minute and a quarter).
  physics_check(brazil_nut check_brazil_nut.py)
  foreach(check bagnold sieving)
    add_test(NAME physics.incline_${check}
      COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_incline.py ${TALUS_BIN}
              ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/incline_${check} ${check})
    set_tests_properties(physics.incline_${check} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  endforeach()
endif()
add_test(NAME cli.checkpoint_resume
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_resume.py ${TALUS_BIN}
          ${CMAKE_CURRENT_BINARY_DIR}/resume ${TALUS_RESUME_SIZE})
add_test(NAME style.layers
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/style/check_layers.py ${PROJECT_SOURCE_DIR}/src/talus)
add_test(NAME style.clang_format
  COMMAND make -s -C ${PROJECT_SOURCE_DIR} format-check)
# ctest runs tests side by side: one OpenMP thread each keeps the cores from being oversubscribed.
set_tests_properties(cli.vtk_read_by_vtk cli.examples_run cli.bad_input_exit_codes cli.tiny_chute_end_to_end
  cli.periodic_chute
  cli.output_folder_and_disk_faults
  cli.sweep_resume_and_failure cli.plot_synthetic_sweep cli.signals_stop_cleanly
  cli.checkpoint_resume cli.bad_inputs_refused PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
set_tests_properties(cli.sweep_on_a_cluster PROPERTIES ENVIRONMENT "${TALUS_RANKS_ENV}")
