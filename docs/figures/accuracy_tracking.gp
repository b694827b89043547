# accuracy_tracking: written by scincus. Edit and rerun from this folder:
#   gnuplot accuracy_tracking.gp
# Data: accuracy_tracking.dat (one block per series, select with 'index').
set terminal pngcairo size 900,640 noenhanced font "Sans,11"
set output "accuracy_tracking.png"
  set multiplot layout 2,1
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: marker localization (6 px markers, blur σ 0.8 px, CNR 5, 192 × 192 frames)"
  set xlabel "CPU µs per marker (whole detection)"
  set ylabel "RMS position error (px)"
  set key top right box opaque
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "reference: the sub-pixel marker centres the synthetic renderer drew (tracking/xray_renderer.hpp)" at graph 0.02, graph 0.95 font ',9'
  set label 2 "centroid, band-pass σ 1.0 px" at first 50.0811875, first 0.198521591 offset 0.8, 0.8 font ',8'
  set label 3 "centroid, band-pass σ 3.0 px" at first 33.8461188, first 0.275419472 offset 0.8, 0.8 font ',8'
  set label 4 "gaussian, band-pass σ 1.0 px" at first 162.305856, first 0.162803383 offset 0.8, 0.8 font ',8'
  set label 5 "gaussian, band-pass σ 1.7 px" at first 155.400444, first 0.163057576 offset 0.8, 0.8 font ',8'
  set label 6 "gaussian, band-pass σ 3.0 px" at first 148.543369, first 0.163196093 offset 0.8, 0.8 font ',8'
  set label 7 "centroid, band-pass σ 1.7 px" at first 30.7506531, first 0.216318143 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: wave fit (10 markers × 500 frames, noise 0.05 mm)"
  set xlabel "CPU ms per fit (FFT guesses and standard errors included)"
  set ylabel "worst relative error of A, λ, f"
  set key top right box opaque
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "reference: the body wave the synthetic trial was built from (core/body_wave.hpp)" at graph 0.02, graph 0.95 font ',9'
  set label 2 "tolerance 1e-02" at first 2.3891756, first 6.06657563e-05 offset 0.8, 0.8 font ',8'
  set label 3 "tolerance 1e-04" at first 1.9646392, first 6.24152373e-05 offset 0.8, 0.8 font ',8'
  set label 4 "tolerance 1e-08" at first 2.3613948, first 6.2440189e-05 offset 0.8, 0.8 font ',8'
  set label 5 "tolerance 1e-10" at first 2.3244278, first 6.2440189e-05 offset 0.8, 0.8 font ',8'
  set label 6 "tolerance 1e-12" at first 2.6685858, first 6.24405743e-05 offset 0.8, 0.8 font ',8'
  set label 7 "tolerance 1e-06" at first 2.0622754, first 6.24152373e-05 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 2 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 3 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  unset multiplot
set output
set terminal svg size 900,640 noenhanced font "Sans,11" background '#ffffff'
set output "accuracy_tracking.svg"
  set multiplot layout 2,1
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: marker localization (6 px markers, blur σ 0.8 px, CNR 5, 192 × 192 frames)"
  set xlabel "CPU µs per marker (whole detection)"
  set ylabel "RMS position error (px)"
  set key top right box opaque
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "reference: the sub-pixel marker centres the synthetic renderer drew (tracking/xray_renderer.hpp)" at graph 0.02, graph 0.95 font ',9'
  set label 2 "centroid, band-pass σ 1.0 px" at first 50.0811875, first 0.198521591 offset 0.8, 0.8 font ',8'
  set label 3 "centroid, band-pass σ 3.0 px" at first 33.8461188, first 0.275419472 offset 0.8, 0.8 font ',8'
  set label 4 "gaussian, band-pass σ 1.0 px" at first 162.305856, first 0.162803383 offset 0.8, 0.8 font ',8'
  set label 5 "gaussian, band-pass σ 1.7 px" at first 155.400444, first 0.163057576 offset 0.8, 0.8 font ',8'
  set label 6 "gaussian, band-pass σ 3.0 px" at first 148.543369, first 0.163196093 offset 0.8, 0.8 font ',8'
  set label 7 "centroid, band-pass σ 1.7 px" at first 30.7506531, first 0.216318143 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 0 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 1 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  reset
  set grid lc rgb '#dddddd'
  set title "tracking: wave fit (10 markers × 500 frames, noise 0.05 mm)"
  set xlabel "CPU ms per fit (FFT guesses and standard errors included)"
  set ylabel "worst relative error of A, λ, f"
  set key top right box opaque
  set logscale x
  set format x '%g'
  set logscale y
  set format y '%g'
  set label 1 "reference: the body wave the synthetic trial was built from (core/body_wave.hpp)" at graph 0.02, graph 0.95 font ',9'
  set label 2 "tolerance 1e-02" at first 2.3891756, first 6.06657563e-05 offset 0.8, 0.8 font ',8'
  set label 3 "tolerance 1e-04" at first 1.9646392, first 6.24152373e-05 offset 0.8, 0.8 font ',8'
  set label 4 "tolerance 1e-08" at first 2.3613948, first 6.2440189e-05 offset 0.8, 0.8 font ',8'
  set label 5 "tolerance 1e-10" at first 2.3244278, first 6.2440189e-05 offset 0.8, 0.8 font ',8'
  set label 6 "tolerance 1e-12" at first 2.6685858, first 6.24405743e-05 offset 0.8, 0.8 font ',8'
  set label 7 "tolerance 1e-06" at first 2.0622754, first 6.24152373e-05 offset 0.8, 0.8 font ',8'
  plot "accuracy_tracking.dat" index 2 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#1b5e9e" title "setting", \
       "accuracy_tracking.dat" index 3 using 1:2 with points pt 7 ps 1.2 lw 1.5 lc rgb "#c0392b" title "default"
  unset multiplot
set output
