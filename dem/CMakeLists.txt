scincus_add_module(dem
  SOURCES accuracy_sweep.cpp contact.cpp scene.cpp engine.cpp walls.cpp effect_registry.cpp
          intruders.cpp bed.cpp
          recorders.cpp simulation.cpp lammps_export.cpp lammps_import.cpp
  DEPENDS scincus_core Eigen3::Eigen OpenMP::OpenMP_CXX)
