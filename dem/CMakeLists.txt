# The shipped scenes' text, compiled in (dem/shipped_scenes.hpp); editing the TOML re-runs this.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/scenes/sandfish_reduced.toml SCINCUS_SANDFISH_REDUCED_TOML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS scenes/sandfish_reduced.toml)
configure_file(shipped_scene_text.cpp.in ${PROJECT_BINARY_DIR}/generated/dem/shipped_scene_text.cpp
               @ONLY)
scincus_add_module(dem
  SOURCES accuracy_sweep.cpp contact.cpp scene.cpp engine.cpp pair_kernel.cpp
          neighbours.cpp walls.cpp effect_registry.cpp
          intruders.cpp body_contacts.cpp rod.cpp swimmer.cpp robot_wave.cpp bed.cpp bed_cache.cpp overlap.cpp
          recorders.cpp simulation.cpp lammps_export.cpp lammps_import.cpp shipped_scenes.cpp
          ${PROJECT_BINARY_DIR}/generated/dem/shipped_scene_text.cpp
  DEPENDS scincus_core Eigen3::Eigen OpenMP::OpenMP_CXX)
# The pair kernel's loops (dem/pair_kernel.cpp) vectorize only with these (dem/contact.hpp, root
# and select): no errno from sqrt, no FP traps (ternaries become blends), and no FP contraction, so
# that a contact computed in a vector lane gives the same bits as one in the scalar remainder. They
# apply to every file of the module, so that code moved between its files computes the same bits.
target_compile_options(scincus_dem PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
