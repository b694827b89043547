# RFT and DEM predicted lags on one body (a documented bench run, docs/rft_model.md).
scincus_add_bench(bench_model_lags SOURCES model_lags_compare.cpp DEPENDS scincus_analysis)
