scincus_add_test(dem_tests
  SOURCES contact_test.cpp two_particle_test.cpp engine_test.cpp bed_test.cpp intruder_test.cpp
          dem_command_test.cpp
  DEPENDS scincus_dem scincus_test_support)
# LAMMPS cross-validation (issue #8); the tests that run LAMMPS skip with a reason without `lmp`.
scincus_add_test(dem_lammps_tests
  SOURCES lammps_export_test.cpp lammps_cross_test.cpp
  DEPENDS scincus_dem scincus_test_support)
