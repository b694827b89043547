scincus_add_module(emg
  SOURCES accuracy_sweep.cpp bursts.cpp edge_refinement.cpp envelope.cpp evaluate.cpp filters.cpp
          highband_power.cpp hum.cpp hysteresis_extent.cpp long_window_energy.cpp low_frequency_burst.cpp
          readers.cpp spectra.cpp sync.cpp synth.cpp
  DEPENDS scincus_core PkgConfig::FFTW3)
