# accuracy_rft_model: written by scincus. Edit and rerun from this folder:
#   gnuplot accuracy_rft_model.gp
# Data: accuracy_rft_model.dat (one block per series, select with 'index').
set terminal pngcairo size 900,520 noenhanced font "Sans,11"
set output "accuracy_rft_model.png"
  reset
  set grid lc rgb '#dddddd'
  set title "rft_model: self-propulsion quadrature (recoil on, A/λ = 0.22, placeholder medium)"
  set xlabel "CPU ms per solve"
  set ylabel "|η − η_ref|"
  set key top right box opaque
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "reference: the same solve with 1024 elements × 2 Gauss points × 1024 phases (η_ref = 0.59108468)" at graph 0.02, graph 0.95 font ',9'
  set label 2 "8 × 1 nodes, 8 phases" at first 0.134346203, first 0.00735784452 offset 0.8, 0.8 font ',8'
  set label 3 "16 × 1 nodes, 16 phases" at first 0.17389953, first 0.00169909142 offset 0.8, 0.8 font ',8'
  set label 4 "32 × 1 nodes, 32 phases" at first 0.295245816, first 0.000350374402 offset 0.8, 0.8 font ',8'
  set label 5 "64 × 1 nodes, 64 phases" at first 0.665539535, first 9.84957224e-05 offset 0.8, 0.8 font ',8'
  set label 6 "128 × 1 nodes, 128 phases" at first 1.9247232, first 2.57522812e-05 offset 0.8, 0.8 font ',8'
  set label 7 "8 × 2 nodes, 16 phases" at first 0.183409493, first 6.14631898e-05 offset 0.8, 0.8 font ',8'
  set label 8 "16 × 2 nodes, 32 phases" at first 0.296826625, first 2.813039e-05 offset 0.8, 0.8 font ',8'
  set label 9 "64 × 2 nodes, 128 phases" at first 1.76427761, first 4.61800574e-08 offset 0.8, 0.8 font ',8'
  set label 10 "128 × 2 nodes, 256 phases" at first 6.7897862, first 2.04130444e-07 offset 0.8, 0.8 font ',8'
  set label 11 "32 × 2 nodes, 64 phases" at first 0.641891766, first 1.77294287e-06 offset 0.8, 0.8 font ',8'
  plot "accuracy_rft_model.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_rft_model.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
set terminal svg size 900,520 noenhanced font "Sans,11" background '#ffffff'
set output "accuracy_rft_model.svg"
  reset
  set grid lc rgb '#dddddd'
  set title "rft_model: self-propulsion quadrature (recoil on, A/λ = 0.22, placeholder medium)"
  set xlabel "CPU ms per solve"
  set ylabel "|η − η_ref|"
  set key top right box opaque
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "reference: the same solve with 1024 elements × 2 Gauss points × 1024 phases (η_ref = 0.59108468)" at graph 0.02, graph 0.95 font ',9'
  set label 2 "8 × 1 nodes, 8 phases" at first 0.134346203, first 0.00735784452 offset 0.8, 0.8 font ',8'
  set label 3 "16 × 1 nodes, 16 phases" at first 0.17389953, first 0.00169909142 offset 0.8, 0.8 font ',8'
  set label 4 "32 × 1 nodes, 32 phases" at first 0.295245816, first 0.000350374402 offset 0.8, 0.8 font ',8'
  set label 5 "64 × 1 nodes, 64 phases" at first 0.665539535, first 9.84957224e-05 offset 0.8, 0.8 font ',8'
  set label 6 "128 × 1 nodes, 128 phases" at first 1.9247232, first 2.57522812e-05 offset 0.8, 0.8 font ',8'
  set label 7 "8 × 2 nodes, 16 phases" at first 0.183409493, first 6.14631898e-05 offset 0.8, 0.8 font ',8'
  set label 8 "16 × 2 nodes, 32 phases" at first 0.296826625, first 2.813039e-05 offset 0.8, 0.8 font ',8'
  set label 9 "64 × 2 nodes, 128 phases" at first 1.76427761, first 4.61800574e-08 offset 0.8, 0.8 font ',8'
  set label 10 "128 × 2 nodes, 256 phases" at first 6.7897862, first 2.04130444e-07 offset 0.8, 0.8 font ',8'
  set label 11 "32 × 2 nodes, 64 phases" at first 0.641891766, first 1.77294287e-06 offset 0.8, 0.8 font ',8'
  plot "accuracy_rft_model.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_rft_model.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
