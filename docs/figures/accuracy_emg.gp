# accuracy_emg: written by scincus. Edit and rerun from this folder:
#   gnuplot accuracy_emg.gp
# Data: accuracy_emg.dat (one block per series, select with 'index').
set terminal pngcairo size 900,520 noenhanced font "Sans,11"
set output "accuracy_emg.png"
  reset
  set grid lc rgb '#dddddd'
  set title "emg: burst onsets (8 channels, 10 kHz, 60 s, 35 % duty)"
  set xlabel "CPU ns per sample (whole pipeline)"
  set ylabel "median |onset error| (ms)"
  set key top right box opaque
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "reference: the onsets the synthetic generator placed (emg/synth.hpp), matched by overlap" at graph 0.02, graph 0.95 font ',9'
  set label 2 "threshold, 20 dB" at first 27.8641833, first 1.10446077 offset 0.8, 0.8 font ',8'
  set label 3 "threshold, 3 dB" at first 30.4975415, first 1.23699125 offset 0.8, 0.8 font ',8'
  set label 4 "double-threshold, 20 dB" at first 27.429041, first 1.08183094 offset 0.8, 0.8 font ',8'
  set label 5 "double-threshold, 10 dB" at first 26.1894748, first 0.769299336 offset 0.8, 0.8 font ',8'
  set label 6 "double-threshold, 3 dB" at first 26.8167252, first 1.20961938 offset 0.8, 0.8 font ',8'
  set label 7 "tkeo, 20 dB" at first 29.2960581, first 1.08508617 offset 0.8, 0.8 font ',8'
  set label 8 "tkeo, 10 dB" at first 28.6989417, first 0.761416846 offset 0.8, 0.8 font ',8'
  set label 9 "tkeo, 3 dB" at first 29.7030427, first 1.21210799 offset 0.8, 0.8 font ',8'
  set label 10 "threshold, 10 dB" at first 29.108066, first 0.769299336 offset 0.8, 0.8 font ',8'
  plot "accuracy_emg.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_emg.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
set terminal svg size 900,520 noenhanced font "Sans,11" background '#ffffff'
set output "accuracy_emg.svg"
  reset
  set grid lc rgb '#dddddd'
  set title "emg: burst onsets (8 channels, 10 kHz, 60 s, 35 % duty)"
  set xlabel "CPU ns per sample (whole pipeline)"
  set ylabel "median |onset error| (ms)"
  set key top right box opaque
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "reference: the onsets the synthetic generator placed (emg/synth.hpp), matched by overlap" at graph 0.02, graph 0.95 font ',9'
  set label 2 "threshold, 20 dB" at first 27.8641833, first 1.10446077 offset 0.8, 0.8 font ',8'
  set label 3 "threshold, 3 dB" at first 30.4975415, first 1.23699125 offset 0.8, 0.8 font ',8'
  set label 4 "double-threshold, 20 dB" at first 27.429041, first 1.08183094 offset 0.8, 0.8 font ',8'
  set label 5 "double-threshold, 10 dB" at first 26.1894748, first 0.769299336 offset 0.8, 0.8 font ',8'
  set label 6 "double-threshold, 3 dB" at first 26.8167252, first 1.20961938 offset 0.8, 0.8 font ',8'
  set label 7 "tkeo, 20 dB" at first 29.2960581, first 1.08508617 offset 0.8, 0.8 font ',8'
  set label 8 "tkeo, 10 dB" at first 28.6989417, first 0.761416846 offset 0.8, 0.8 font ',8'
  set label 9 "tkeo, 3 dB" at first 29.7030427, first 1.21210799 offset 0.8, 0.8 font ',8'
  set label 10 "threshold, 10 dB" at first 29.108066, first 0.769299336 offset 0.8, 0.8 font ',8'
  plot "accuracy_emg.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_emg.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
