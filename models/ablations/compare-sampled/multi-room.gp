set datafile separator ','
set grid
set autoscale xfix
set terminal pngcairo size 900,560 font ',11'
set output 'multi-room_entropy.png'
set title 'multi-room: mean belief entropy, 5-95 percentile band'
set xlabel 'time step'
set ylabel 'H_{/Symbol m} (bits)'
set yrange [0:1.02]
set key top right
plot 'full-1M-sampled-multi-room.curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, 'full-1M-sampled-multi-room.curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'full-1M-sampled', 'no-entropy-maps-1M-sampled-multi-room.curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#d62728' notitle, 'no-entropy-maps-1M-sampled-multi-room.curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#d62728' title 'no-entropy-maps-1M-sampled', 'no-action-vector-1M-sampled-multi-room.curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#2ca02c' notitle, 'no-action-vector-1M-sampled-multi-room.curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#2ca02c' title 'no-action-vector-1M-sampled', 'no-depth-1M-sampled-multi-room.curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#ff7f0e' notitle, 'no-depth-1M-sampled-multi-room.curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#ff7f0e' title 'no-depth-1M-sampled', 0.05 with lines dt 2 lw 1 lc rgb 'black' title 'β = 0.05'
set output 'multi-room_success.png'
set title 'multi-room: episodes successful (H_{/Symbol m} < 0.05)'
set ylabel 'success rate (%)'
set yrange [0:102]
set key bottom right
plot 'full-1M-sampled-multi-room.curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#1f77b4' title 'full-1M-sampled', 'no-entropy-maps-1M-sampled-multi-room.curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#d62728' title 'no-entropy-maps-1M-sampled', 'no-action-vector-1M-sampled-multi-room.curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#2ca02c' title 'no-action-vector-1M-sampled', 'no-depth-1M-sampled-multi-room.curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#ff7f0e' title 'no-depth-1M-sampled'
set terminal svg size 900,560 dynamic font 'sans,11'
set output 'multi-room_entropy.svg'
set title 'multi-room: mean belief entropy, 5-95 percentile band'
set xlabel 'time step'
set ylabel 'H_{/Symbol m} (bits)'
set yrange [0:1.02]
set key top right
plot 'full-1M-sampled-multi-room.curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#1f77b4' notitle, 'full-1M-sampled-multi-room.curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'full-1M-sampled', 'no-entropy-maps-1M-sampled-multi-room.curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#d62728' notitle, 'no-entropy-maps-1M-sampled-multi-room.curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#d62728' title 'no-entropy-maps-1M-sampled', 'no-action-vector-1M-sampled-multi-room.curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#2ca02c' notitle, 'no-action-vector-1M-sampled-multi-room.curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#2ca02c' title 'no-action-vector-1M-sampled', 'no-depth-1M-sampled-multi-room.curves.csv' every ::1 using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '#ff7f0e' notitle, 'no-depth-1M-sampled-multi-room.curves.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#ff7f0e' title 'no-depth-1M-sampled', 0.05 with lines dt 2 lw 1 lc rgb 'black' title 'β = 0.05'
set output 'multi-room_success.svg'
set title 'multi-room: episodes successful (H_{/Symbol m} < 0.05)'
set ylabel 'success rate (%)'
set yrange [0:102]
set key bottom right
plot 'full-1M-sampled-multi-room.curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#1f77b4' title 'full-1M-sampled', 'no-entropy-maps-1M-sampled-multi-room.curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#d62728' title 'no-entropy-maps-1M-sampled', 'no-action-vector-1M-sampled-multi-room.curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#2ca02c' title 'no-action-vector-1M-sampled', 'no-depth-1M-sampled-multi-room.curves.csv' every ::1 using 1:($5*100) with lines lw 2 lc rgb '#ff7f0e' title 'no-depth-1M-sampled'
unset output
