# Drawn by m3po plot. Redraw with `gnuplot study-eps_pi-ant-fwd-bwd.gp` in this folder.
if (!exists("datafile")) datafile = 'study-eps_pi-ant-fwd-bwd.csv'
if (!exists("outfile")) outfile = 'study-eps_pi-ant-fwd-bwd.png'
set terminal pngcairo size 900,500 enhanced font 'sans,10'
set output outfile
set datafile separator comma
set title 'eps_pi at each resolution s (units pre-tanh, joint; mean across runs)' noenhanced
set xlabel 'samples'
set ylabel 'eps_pi' noenhanced
set yrange [0:1.02]
set grid
set key below noenhanced
set arrow from graph 0, first 0.05 to graph 1, first 0.05 nohead dt 2 lc rgb 'gray40'
set arrow from graph 0, first 0.95 to graph 1, first 0.95 nohead dt 2 lc rgb 'gray40'
plot datafile index 0 skip 1 using 2:4 with linespoints pt 7 ps 0.5 lw 2 lc 1 title 's = 0.1', \
  datafile index 1 skip 1 using 2:4 with linespoints pt 7 ps 0.5 lw 2 lc 2 title 's = 0.3', \
  datafile index 2 skip 1 using 2:4 with linespoints pt 7 ps 0.5 lw 2 lc 3 title 's = 1', \
  datafile index 3 skip 1 using 2:4 with linespoints pt 7 ps 0.5 lw 2 lc 4 title 's = 3', \
  datafile index 4 skip 1 using 2:4 with linespoints pt 7 ps 0.5 lw 2 lc 5 title 's = 10'
unset output
