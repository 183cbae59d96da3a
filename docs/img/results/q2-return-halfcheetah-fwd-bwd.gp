# Drawn by m3po plot. Redraw with `gnuplot q2-return-halfcheetah-fwd-bwd.gp` in this folder.
if (!exists("datafile")) datafile = 'q2-return-halfcheetah-fwd-bwd.csv'
if (!exists("outfile")) outfile = 'q2-return-halfcheetah-fwd-bwd.png'
set terminal pngcairo size 900,500 enhanced font 'sans,10'
set output outfile
set datafile separator comma
set title 'mean and standard deviation across seeds'
set xlabel 'samples'
set ylabel 'return_mean' noenhanced
set grid
set key below noenhanced
set style fill transparent solid 0.25 noborder
plot datafile index 0 skip 1 using 3:($5-$6):($5+$6) with filledcurves lc 1 notitle, \
  datafile index 0 skip 1 using 3:5 with linespoints pt 7 ps 0.6 lw 2 lc 1 title 'bound-kmax-25 / halfcheetah-fwd-bwd (3 seeds)', \
  datafile index 1 skip 1 using 3:($5-$6):($5+$6) with filledcurves lc 2 notitle, \
  datafile index 1 skip 1 using 3:5 with linespoints pt 7 ps 0.6 lw 2 lc 2 title 'fixed-1 / halfcheetah-fwd-bwd (3 seeds)', \
  datafile index 2 skip 1 using 3:($5-$6):($5+$6) with filledcurves lc 3 notitle, \
  datafile index 2 skip 1 using 3:5 with linespoints pt 7 ps 0.6 lw 2 lc 3 title 'fixed-5 / halfcheetah-fwd-bwd (2 seeds)'
unset output
