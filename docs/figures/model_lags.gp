# RFT and DEM on one body (docs/rft_model.md): the joint torque τ(s,t) of each and the onset
# phase each predicts along the body. Data from bench_model_lags (bench/analysis); run
# `gnuplot model_lags.gp` in this folder.
set encoding utf8
set terminal pngcairo size 1200,420 noenhanced font 'Sans,11'
set output 'model_lags.png'
set multiplot layout 1,3 title 'Tapered 12 cm sandfish body, A/λ = 0.2, 2 Hz, 1.4 cm deep in 3 mm glass: RFT (glass_3mm_dem, recoil, flat-plate head) and DEM (reduced bed); τ of each scaled by its largest |τ|' font ',10'
set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')
set cbrange [-1:1]
set view map
set xlabel 's / L'
set ylabel 'time (cycles)'
set xrange [0:1]
unset colorbox
set title 'RFT τ(s,t)' font ',10'
splot 'torque_rft.dat' using 2:1:3 with pm3d notitle
set colorbox
set cblabel 'τ / max|τ|'
set ylabel 'time (cycles from the start)'
set title 'DEM τ(s,t), raw' font ',10'
splot 'torque_dem.dat' using 2:1:3 with pm3d notitle
unset view
set title 'predicted onset lag (left and right pooled)' font ',10'
set datafile separator ','
set xlabel 's (SVL)'
set ylabel 'lag (cycles)'
set xrange [0.2:1.6]
set yrange [-0.5:0.5]
set grid lc rgb '#dddddd'
set key outside below center horizontal
set bmargin 5
plot 'model_lags.csv' using 2:3 every ::1 with lines lw 2 lc rgb '#c0392b' title 'RFT', \
     'model_lags.csv' using 2:4:7 every ::1 with yerrorbars pt 7 ps 0.6 lc rgb '#1b5e9e' title 'DEM ± SE', \
     'model_lags.csv' using 2:4 every ::1 with lines lc rgb '#1b5e9e' notitle
unset multiplot
