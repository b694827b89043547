# The DEM figures of docs/dem.md from their CSV files: gnuplot dem_figures.gp (from this folder).
set encoding utf8
set datafile separator ','
set terminal pngcairo size 900,420 noenhanced font 'Sans,11'
set grid lc rgb '#dddddd'

set output 'dem_sandfish_speed.png'
set multiplot layout 1,2 title 'DEM sandfish swimmer, 3 mm glass, tapered 12 cm body, 2 Hz (one run per point)' font ',10'
set xlabel 'A / λ'
set ylabel 'speed (body lengths per cycle)'
set xrange [0.05:0.45]
set yrange [0:0.5]
set key outside below center horizontal
plot 'dem_sandfish_speed.csv' using 1:3 every ::1 with linespoints pt 7 lc rgb '#1b5e9e' title 'DEM', \
     '+' using (0.23):(0.41):(0.01) every ::0::0 with yerrorbars pt 6 ps 1.5 lc rgb '#c0392b' title 'papers: peak 0.41 at A/λ 0.23'
set ylabel 'η = v_x / v_w'
set yrange [0:0.8]
plot 'dem_sandfish_speed.csv' using 1:2 every ::1 with linespoints pt 7 lc rgb '#1b5e9e' title 'DEM'
unset multiplot

set output 'dem_free_depth_z.png'
set xlabel 'time (s)'
set ylabel 'body centre above the floor (cm)'
set autoscale
set key off
set title 'DEM robot-form swimmer released at 2.00 cm depth (tiny_swimmer, 2 Hz): z(t)' font ',10'
plot 'dem_free_depth_z.csv' using 1:($2*100) every ::1 with lines lw 2 lc rgb '#1b5e9e'
