scincus_add_module(report
  SOURCES gnuplot.cpp html.cpp csv.cpp
  DEPENDS scincus_core)
