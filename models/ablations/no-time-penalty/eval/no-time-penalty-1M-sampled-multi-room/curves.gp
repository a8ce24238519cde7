set datafile separator ','
set grid
set autoscale xfix
set terminal pngcairo size 900,560 font ',11'
set output 'curves_entropy.png'
set title 'multi-room: mean belief entropy, 5-95 percentile band'
set xlabel 'time step'
set ylabel 'H_{/Symbol m} (bits)'
set yrange [0:1.02]
set key top right
plot 'curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, 'curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'no-time-penalty-1M-sampled', 0.05 with lines dt 2 lw 1 lc rgb 'black' title 'β = 0.05'
set output 'curves_success.png'
set title 'multi-room: episodes successful (H_{/Symbol m} < 0.05)'
set ylabel 'success rate (%)'
set yrange [0:102]
set key bottom right
plot 'curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#1f77b4' title 'no-time-penalty-1M-sampled'
set terminal svg size 900,560 dynamic font 'sans,11'
set output 'curves_entropy.svg'
set title 'multi-room: mean belief entropy, 5-95 percentile band'
set xlabel 'time step'
set ylabel 'H_{/Symbol m} (bits)'
set yrange [0:1.02]
set key top right
plot 'curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, 'curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'no-time-penalty-1M-sampled', 0.05 with lines dt 2 lw 1 lc rgb 'black' title 'β = 0.05'
set output 'curves_success.svg'
set title 'multi-room: episodes successful (H_{/Symbol m} < 0.05)'
set ylabel 'success rate (%)'
set yrange [0:102]
set key bottom right
plot 'curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#1f77b4' title 'no-time-penalty-1M-sampled'
unset output
