# accuracy_dem: written by scincus. Edit and rerun from this folder:
#   gnuplot accuracy_dem.gp
# Data: accuracy_dem.dat (one block per series, select with 'index').
set encoding utf8
set terminal pngcairo size 900,520 noenhanced font "Sans,11"
set output "accuracy_dem.png"
  reset
  set grid lc rgb '#dddddd'
  set title "dem: time step (head-on elastic collision of two 3 mm glass grains at 0.5 m/s)\nreference: the analytic Hertz solution: δ_max = 2.368e-05 m, t_c = 0.0001394 s (dem/contact.hpp)"
  set xlabel "CPU µs per collision"
  set ylabel "max relative error of overlap and duration"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "dt = t_c/5" at first 15.62306, first 0.02451273 offset 0.8, 0.8 font ',8'
  set label 2 "dt = t_c/10" at first 17.44178, first 0.00580170261 offset 0.8, 0.8 font ',8'
  set label 3 "dt = t_c/50" at first 78.52358, first 0.000209967671 offset 0.8, 0.8 font ',8'
  set label 4 "dt = t_c/100" at first 154.74208, first 5.20228096e-05 offset 0.8, 0.8 font ',8'
  set label 5 "dt = t_c/20" at first 33.51244, first 0.00134522549 offset 0.8, 0.8 font ',8'
  plot "accuracy_dem.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_dem.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
set terminal svg size 900,520 noenhanced font "Sans,11" background '#ffffff'
set output "accuracy_dem.svg"
  reset
  set grid lc rgb '#dddddd'
  set title "dem: time step (head-on elastic collision of two 3 mm glass grains at 0.5 m/s)\nreference: the analytic Hertz solution: δ_max = 2.368e-05 m, t_c = 0.0001394 s (dem/contact.hpp)"
  set xlabel "CPU µs per collision"
  set ylabel "max relative error of overlap and duration"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "dt = t_c/5" at first 15.62306, first 0.02451273 offset 0.8, 0.8 font ',8'
  set label 2 "dt = t_c/10" at first 17.44178, first 0.00580170261 offset 0.8, 0.8 font ',8'
  set label 3 "dt = t_c/50" at first 78.52358, first 0.000209967671 offset 0.8, 0.8 font ',8'
  set label 4 "dt = t_c/100" at first 154.74208, first 5.20228096e-05 offset 0.8, 0.8 font ',8'
  set label 5 "dt = t_c/20" at first 33.51244, first 0.00134522549 offset 0.8, 0.8 font ',8'
  plot "accuracy_dem.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_dem.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
