# accuracy_rft_model: written by scincus. Edit and rerun from this folder:
#   gnuplot accuracy_rft_model.gp
# Data: accuracy_rft_model.dat (one block per series, select with 'index').
set encoding utf8
set terminal pngcairo size 900,520 noenhanced font "Sans,11"
set output "accuracy_rft_model.png"
  reset
  set grid lc rgb '#dddddd'
  set title "rft_model: self-propulsion quadrature (recoil on, A/λ = 0.22, placeholder medium)\nreference: the same solve with 1024 elements × 2 Gauss points × 1024 phases (η_ref = 0.59108468)"
  set xlabel "CPU ms per solve"
  set ylabel "|η − η_ref|"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "8 × 1 nodes, 8 phases" at first 0.130805447, first 0.00735784452 offset 0.8, 0.8 font ',8'
  set label 2 "16 × 1 nodes, 16 phases" at first 0.162123628, first 0.00169909142 offset 0.8, 0.8 font ',8'
  set label 3 "32 × 1 nodes, 32 phases" at first 0.257350767, first 0.000350374402 offset 0.8, 0.8 font ',8'
  set label 4 "64 × 1 nodes, 64 phases" at first 0.57272094, first 9.84957224e-05 offset 0.8, 0.8 font ',8'
  set label 5 "128 × 1 nodes, 128 phases" at first 1.58227552, first 2.57522812e-05 offset 0.8, 0.8 font ',8'
  set label 6 "8 × 2 nodes, 16 phases" at first 0.166182941, first 6.14631898e-05 offset 0.8, 0.8 font ',8'
  set label 7 "16 × 2 nodes, 32 phases" at first 0.256112405, first 2.813039e-05 offset 0.8, 0.8 font ',8'
  set label 8 "64 × 2 nodes, 128 phases" at first 1.47852969, first 4.61800574e-08 offset 0.8, 0.8 font ',8'
  set label 9 "128 × 2 nodes, 256 phases" at first 5.08409067, first 2.04130444e-07 offset 0.8, 0.8 font ',8'
  set label 10 "32 × 2 nodes, 64 phases" at first 0.531628716, first 1.77294287e-06 offset 0.8, 0.8 font ',8'
  plot "accuracy_rft_model.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_rft_model.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
set terminal svg size 900,520 noenhanced font "Sans,11" background '#ffffff'
set output "accuracy_rft_model.svg"
  reset
  set grid lc rgb '#dddddd'
  set title "rft_model: self-propulsion quadrature (recoil on, A/λ = 0.22, placeholder medium)\nreference: the same solve with 1024 elements × 2 Gauss points × 1024 phases (η_ref = 0.59108468)"
  set xlabel "CPU ms per solve"
  set ylabel "|η − η_ref|"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "8 × 1 nodes, 8 phases" at first 0.130805447, first 0.00735784452 offset 0.8, 0.8 font ',8'
  set label 2 "16 × 1 nodes, 16 phases" at first 0.162123628, first 0.00169909142 offset 0.8, 0.8 font ',8'
  set label 3 "32 × 1 nodes, 32 phases" at first 0.257350767, first 0.000350374402 offset 0.8, 0.8 font ',8'
  set label 4 "64 × 1 nodes, 64 phases" at first 0.57272094, first 9.84957224e-05 offset 0.8, 0.8 font ',8'
  set label 5 "128 × 1 nodes, 128 phases" at first 1.58227552, first 2.57522812e-05 offset 0.8, 0.8 font ',8'
  set label 6 "8 × 2 nodes, 16 phases" at first 0.166182941, first 6.14631898e-05 offset 0.8, 0.8 font ',8'
  set label 7 "16 × 2 nodes, 32 phases" at first 0.256112405, first 2.813039e-05 offset 0.8, 0.8 font ',8'
  set label 8 "64 × 2 nodes, 128 phases" at first 1.47852969, first 4.61800574e-08 offset 0.8, 0.8 font ',8'
  set label 9 "128 × 2 nodes, 256 phases" at first 5.08409067, first 2.04130444e-07 offset 0.8, 0.8 font ',8'
  set label 10 "32 × 2 nodes, 64 phases" at first 0.531628716, first 1.77294287e-06 offset 0.8, 0.8 font ',8'
  plot "accuracy_rft_model.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_rft_model.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
set output
