# accuracy_emg: written by scincus. Edit and rerun from this folder:
#   gnuplot accuracy_emg.gp
# Data: accuracy_emg.dat (one block per series, select with 'index').
set encoding utf8
set terminal pngcairo size 900,520 noenhanced font "Sans,11"
set output "accuracy_emg.png"
  reset
  set grid lc rgb '#dddddd'
  set title "emg: burst onsets (8 channels, 10 kHz, 60 s, 35 % duty)\nreference: the onsets the synthetic generator placed (emg/synth.hpp), matched by overlap"
  set xlabel "CPU ns per sample (whole pipeline)"
  set ylabel "median |onset error| (ms)"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "threshold, 20 dB" at first 35.001576, first 0.551432097 offset 0.8, 0.8 font ',8'
  set label 2 "threshold, 3 dB" at first 34.6624665, first 1.32021892 offset 0.8, 0.8 font ',8'
  set label 3 "double-threshold, 20 dB" at first 32.3417113, first 0.556863253 offset 0.8, 0.8 font ',8'
  set label 4 "double-threshold, 10 dB" at first 32.4303121, first 0.975471487 offset 0.8, 0.8 font ',8'
  set label 5 "double-threshold, 3 dB" at first 32.1576373, first 1.32357679 offset 0.8, 0.8 font ',8'
  set label 6 "tkeo, 20 dB" at first 36.4588644, first 0.558282099 offset 0.8, 0.8 font ',8'
  set label 7 "tkeo, 10 dB" at first 35.41402, first 0.99331493 offset 0.8, 0.8 font ',8'
  set label 8 "tkeo, 3 dB" at first 34.9721137, first 1.31705854 offset 0.8, 0.8 font ',8'
  set label 9 "threshold, 10 dB" at first 34.9173185, first 0.984905091 offset 0.8, 0.8 font ',8'
  plot "accuracy_emg.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_emg.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
set terminal svg size 900,520 noenhanced font "Sans,11" background '#ffffff'
set output "accuracy_emg.svg"
  reset
  set grid lc rgb '#dddddd'
  set title "emg: burst onsets (8 channels, 10 kHz, 60 s, 35 % duty)\nreference: the onsets the synthetic generator placed (emg/synth.hpp), matched by overlap"
  set xlabel "CPU ns per sample (whole pipeline)"
  set ylabel "median |onset error| (ms)"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "threshold, 20 dB" at first 35.001576, first 0.551432097 offset 0.8, 0.8 font ',8'
  set label 2 "threshold, 3 dB" at first 34.6624665, first 1.32021892 offset 0.8, 0.8 font ',8'
  set label 3 "double-threshold, 20 dB" at first 32.3417113, first 0.556863253 offset 0.8, 0.8 font ',8'
  set label 4 "double-threshold, 10 dB" at first 32.4303121, first 0.975471487 offset 0.8, 0.8 font ',8'
  set label 5 "double-threshold, 3 dB" at first 32.1576373, first 1.32357679 offset 0.8, 0.8 font ',8'
  set label 6 "tkeo, 20 dB" at first 36.4588644, first 0.558282099 offset 0.8, 0.8 font ',8'
  set label 7 "tkeo, 10 dB" at first 35.41402, first 0.99331493 offset 0.8, 0.8 font ',8'
  set label 8 "tkeo, 3 dB" at first 34.9721137, first 1.31705854 offset 0.8, 0.8 font ',8'
  set label 9 "threshold, 10 dB" at first 34.9173185, first 0.984905091 offset 0.8, 0.8 font ',8'
  plot "accuracy_emg.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_emg.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
