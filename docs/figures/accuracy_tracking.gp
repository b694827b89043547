# accuracy_tracking: written by scincus. Edit and rerun from this folder:
#   gnuplot accuracy_tracking.gp
# Data: accuracy_tracking.dat (one block per series, select with 'index').
set encoding utf8
set terminal pngcairo size 900,900 noenhanced font "Sans,11"
set output "accuracy_tracking.png"
  set multiplot layout 3,1
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: marker localization (6 px markers, blur σ 0.8 px, CNR 5, 192 × 192 frames)\nreference: the sub-pixel marker centres the synthetic renderer drew (tracking/xray_renderer.hpp)"
  set xlabel "CPU µs per marker (whole detection)"
  set ylabel "RMS position error (px)"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "model, band-pass σ 1.0 px, auto spot" at first 73.23915, first 0.153592591 offset 0.8, 0.8 font ',8'
  set label 2 "model, band-pass σ 3.0 px, auto spot" at first 69.2932312, first 0.15359237 offset 0.8, 0.8 font ',8'
  set label 3 "centroid, band-pass σ 1.0 px" at first 61.4437219, first 0.198856397 offset 0.8, 0.8 font ',8'
  set label 4 "centroid, band-pass σ 1.7 px" at first 59.4452687, first 0.216236871 offset 0.8, 0.8 font ',8'
  set label 5 "centroid, band-pass σ 3.0 px" at first 62.732675, first 0.275152986 offset 0.8, 0.8 font ',8'
  set label 6 "gaussian, band-pass σ 1.0 px" at first 181.327591, first 0.163023929 offset 0.8, 0.8 font ',8'
  set label 7 "gaussian, band-pass σ 1.7 px" at first 176.849419, first 0.163070244 offset 0.8, 0.8 font ',8'
  set label 8 "gaussian, band-pass σ 3.0 px" at first 179.909753, first 0.163196093 offset 0.8, 0.8 font ',8'
  set label 9 "model, band-pass σ 1.7 px, gaussian spot" at first 75.9258406, first 0.188535732 offset 0.8, 0.8 font ',8'
  set label 10 "model, band-pass σ 1.7 px, disc spot" at first 70.8094875, first 0.153908538 offset 0.8, 0.8 font ',8'
  set label 11 "reference: difference of Gaussians + 3-iteration weighted centroid" at first 413.702466, first 0.228315139 offset 0.8, 0.8 font ',8'
  set label 12 "model, band-pass σ 1.7 px, auto spot" at first 69.0702281, first 0.15359237 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: marker localization on textured frames (grain 3 px at 4 %, 25 % vignetting, CNR 5, 6 px markers, 192 × 192)\nreference: the sub-pixel marker centres the synthetic renderer drew (tracking/xray_renderer.hpp)"
  set xlabel "CPU µs per marker (whole detection)"
  set ylabel "RMS position error (px)"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "centroid, band-pass σ 1.7 px" at first 61.6901969, first 0.780003447 offset 0.8, 0.8 font ',8'
  set label 2 "gaussian, band-pass σ 1.7 px" at first 178.633491, first 0.353542406 offset 0.8, 0.8 font ',8'
  set label 3 "model, band-pass σ 1.7 px, gaussian spot" at first 72.7492406, first 0.283581955 offset 0.8, 0.8 font ',8'
  set label 4 "model, band-pass σ 1.7 px, disc spot" at first 69.7938969, first 0.248768934 offset 0.8, 0.8 font ',8'
  set label 5 "reference: difference of Gaussians + 3-iteration weighted centroid" at first 405.636859, first 0.280727676 offset 0.8, 0.8 font ',8'
  set label 6 "model, band-pass σ 1.7 px, auto spot" at first 70.464475, first 0.26116097 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 2 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 3 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: wave fit (10 markers × 500 frames, noise 0.05 mm)\nreference: the body wave the synthetic trial was built from (core/body_wave.hpp)"
  set xlabel "CPU ms per fit (FFT guesses and standard errors included)"
  set ylabel "worst relative error of A, λ, f"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "tolerance 1e-02" at first 2.4705872, first 6.06657563e-05 offset 0.8, 0.8 font ',8'
  set label 2 "tolerance 1e-04" at first 2.1800918, first 6.24152373e-05 offset 0.8, 0.8 font ',8'
  set label 3 "tolerance 1e-08" at first 2.4024251, first 6.2440189e-05 offset 0.8, 0.8 font ',8'
  set label 4 "tolerance 1e-10" at first 2.4508037, first 6.2440189e-05 offset 0.8, 0.8 font ',8'
  set label 5 "tolerance 1e-12" at first 3.1976658, first 6.24405743e-05 offset 0.8, 0.8 font ',8'
  set label 6 "tolerance 1e-06" at first 1.9924523, first 6.24152373e-05 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 4 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 5 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  unset multiplot
set output
set terminal svg size 900,900 noenhanced font "Sans,11" background '#ffffff'
set output "accuracy_tracking.svg"
  set multiplot layout 3,1
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: marker localization (6 px markers, blur σ 0.8 px, CNR 5, 192 × 192 frames)\nreference: the sub-pixel marker centres the synthetic renderer drew (tracking/xray_renderer.hpp)"
  set xlabel "CPU µs per marker (whole detection)"
  set ylabel "RMS position error (px)"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "model, band-pass σ 1.0 px, auto spot" at first 73.23915, first 0.153592591 offset 0.8, 0.8 font ',8'
  set label 2 "model, band-pass σ 3.0 px, auto spot" at first 69.2932312, first 0.15359237 offset 0.8, 0.8 font ',8'
  set label 3 "centroid, band-pass σ 1.0 px" at first 61.4437219, first 0.198856397 offset 0.8, 0.8 font ',8'
  set label 4 "centroid, band-pass σ 1.7 px" at first 59.4452687, first 0.216236871 offset 0.8, 0.8 font ',8'
  set label 5 "centroid, band-pass σ 3.0 px" at first 62.732675, first 0.275152986 offset 0.8, 0.8 font ',8'
  set label 6 "gaussian, band-pass σ 1.0 px" at first 181.327591, first 0.163023929 offset 0.8, 0.8 font ',8'
  set label 7 "gaussian, band-pass σ 1.7 px" at first 176.849419, first 0.163070244 offset 0.8, 0.8 font ',8'
  set label 8 "gaussian, band-pass σ 3.0 px" at first 179.909753, first 0.163196093 offset 0.8, 0.8 font ',8'
  set label 9 "model, band-pass σ 1.7 px, gaussian spot" at first 75.9258406, first 0.188535732 offset 0.8, 0.8 font ',8'
  set label 10 "model, band-pass σ 1.7 px, disc spot" at first 70.8094875, first 0.153908538 offset 0.8, 0.8 font ',8'
  set label 11 "reference: difference of Gaussians + 3-iteration weighted centroid" at first 413.702466, first 0.228315139 offset 0.8, 0.8 font ',8'
  set label 12 "model, band-pass σ 1.7 px, auto spot" at first 69.0702281, first 0.15359237 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: marker localization on textured frames (grain 3 px at 4 %, 25 % vignetting, CNR 5, 6 px markers, 192 × 192)\nreference: the sub-pixel marker centres the synthetic renderer drew (tracking/xray_renderer.hpp)"
  set xlabel "CPU µs per marker (whole detection)"
  set ylabel "RMS position error (px)"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "centroid, band-pass σ 1.7 px" at first 61.6901969, first 0.780003447 offset 0.8, 0.8 font ',8'
  set label 2 "gaussian, band-pass σ 1.7 px" at first 178.633491, first 0.353542406 offset 0.8, 0.8 font ',8'
  set label 3 "model, band-pass σ 1.7 px, gaussian spot" at first 72.7492406, first 0.283581955 offset 0.8, 0.8 font ',8'
  set label 4 "model, band-pass σ 1.7 px, disc spot" at first 69.7938969, first 0.248768934 offset 0.8, 0.8 font ',8'
  set label 5 "reference: difference of Gaussians + 3-iteration weighted centroid" at first 405.636859, first 0.280727676 offset 0.8, 0.8 font ',8'
  set label 6 "model, band-pass σ 1.7 px, auto spot" at first 70.464475, first 0.26116097 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 2 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 3 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: wave fit (10 markers × 500 frames, noise 0.05 mm)\nreference: the body wave the synthetic trial was built from (core/body_wave.hpp)"
  set xlabel "CPU ms per fit (FFT guesses and standard errors included)"
  set ylabel "worst relative error of A, λ, f"
  set key outside below center horizontal maxcols 2 box
  set bmargin 5
  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "tolerance 1e-02" at first 2.4705872, first 6.06657563e-05 offset 0.8, 0.8 font ',8'
  set label 2 "tolerance 1e-04" at first 2.1800918, first 6.24152373e-05 offset 0.8, 0.8 font ',8'
  set label 3 "tolerance 1e-08" at first 2.4024251, first 6.2440189e-05 offset 0.8, 0.8 font ',8'
  set label 4 "tolerance 1e-10" at first 2.4508037, first 6.2440189e-05 offset 0.8, 0.8 font ',8'
  set label 5 "tolerance 1e-12" at first 3.1976658, first 6.24405743e-05 offset 0.8, 0.8 font ',8'
  set label 6 "tolerance 1e-06" at first 1.9924523, first 6.24152373e-05 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 4 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 5 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  unset multiplot
set output
