scincus_add_test(rft_model_tests
  SOURCES force_law_test.cpp forcelaw_fit_test.cpp self_propulsion_test.cpp wrench_kernel_test.cpp
          rft_cli_test.cpp recoil_balance_test.cpp
  DEPENDS scincus_rft_model scincus_test_support)
