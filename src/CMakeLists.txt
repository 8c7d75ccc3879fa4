add_library(talus_lib STATIC
  # core
  talus/core/child_process.cpp
  talus/core/comm.cpp
  talus/core/launcher.cpp
  # state
  talus/state/particle_store.cpp
  # geometry
  talus/geometry/base_profile.cpp
  talus/geometry/chute.cpp
  talus/geometry/chute_surface.cpp
  talus/geometry/cross_section.cpp
  talus/geometry/triangle_mesh.cpp
  talus/geometry/mesh_section.cpp
  # io
  talus/io/atomic_file.cpp
  talus/io/folder_lock.cpp
  talus/io/checkpoint_file.cpp
  talus/io/lammps_dump.cpp
  talus/io/stl_file.cpp
  talus/io/toml_reader.cpp
  # neighbor
  talus/neighbor/cell_grid.cpp
  talus/neighbor/verlet_list.cpp
  talus/neighbor/wall_candidates.cpp
  # contact
  talus/contact/contact_store.cpp
  talus/contact/force_loops.cpp
  talus/contact/pair_table.cpp
  # integrate
  talus/integrate/velocity_verlet.cpp
  # engine
  talus/engine/domain.cpp
  talus/engine/observer.cpp
  talus/engine/runner.cpp
  talus/engine/simulation.cpp
  # insert
  talus/insert/composition.cpp
  talus/insert/random_fill.cpp
  talus/insert/size_distribution.cpp
  talus/insert/insertion.cpp
  talus/insert/outlet.cpp
  # output
  talus/output/progress.cpp
  talus/output/segregation_writer.cpp
  talus/output/fields_writer.cpp
  talus/output/trajectory_writer.cpp
  talus/output/vtk_writer.cpp
  talus/output/wall_load_writer.cpp
  talus/output/sensor_writer.cpp
  # chute
  talus/chute/chute_output.cpp
  talus/chute/chute_run.cpp
  talus/chute/collection.cpp
  talus/chute/exit_removal.cpp
  talus/chute/fill_depth.cpp
  talus/chute/inflow.cpp
  talus/chute/roughness.cpp
  talus/chute/section_monitor.cpp
  talus/chute/flow_regime.cpp
  # config
  talus/config/case_file.cpp
  talus/config/chute_case.cpp
  talus/config/outputs.cpp
  talus/config/insert_case.cpp
  # run
  talus/run/check_report.cpp
  talus/run/bead_flow.cpp
  talus/run/checkpointer.cpp
  talus/run/figures.cpp
  talus/run/results_folder.cpp
  talus/run/run_case.cpp
  talus/run/run_command.cpp
  talus/run/summary.cpp
  # sweep
  talus/sweep/sweep.cpp
  talus/sweep/launcher.cpp
  talus/sweep/sweep_runner.cpp
  talus/sweep/sweep_spec.cpp
  talus/sweep/sweep_table.cpp
  talus/sweep/statistics.cpp
)
target_include_directories(talus_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(talus_lib PUBLIC TALUS_VERSION="${PROJECT_VERSION}"
  PRIVATE TALUS_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
target_link_libraries(talus_lib PUBLIC tomlplusplus::tomlplusplus fmt::fmt OpenMP::OpenMP_CXX ZLIB::ZLIB)
target_compile_options(talus_lib PRIVATE ${TALUS_WARNINGS})
if(TALUS_WITH_MPI)
  target_link_libraries(talus_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(talus_lib PUBLIC TALUS_WITH_MPI)
endif()
