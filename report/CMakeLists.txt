scincus_add_module(report
  SOURCES accuracy_page.cpp burst_csv.cpp gnuplot.cpp html.cpp csv.cpp trace.cpp
  DEPENDS scincus_core)
