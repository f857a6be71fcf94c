# waves_plot.gp: depth and pitch of a wave run and its calm-water reference on the same axes
# (the `manoeuvre_waves` target), whole run on the left, a zoom on the right, and the wave
# elevation at the vehicle. Plain run CSVs (manoeuvre_figures plain) with time, z, theta,
# wave_elevation.
#   gnuplot -e "calm='calm.plain.csv'; waves='waves.plain.csv'; png='out.png'; ttl='...'; \
#               from=60; zoom=60" waves_plot.gp
if (!exists("calm") || !exists("waves") || !exists("png")) {
    print "waves_plot.gp: set calm='CALM.csv', waves='WAVES.csv', png='OUT.png'"; exit status 2
}
if (!exists("ttl")) { ttl = "Depth and pitch in waves vs calm water" }
if (!exists("from")) { from = 60 }   # statistics (in the keys) from this time on
if (!exists("zoom")) { zoom = 60 }   # length of the zoom window at the end of the run, s
set datafile separator comma
rad2deg = 180.0/pi

# standard deviations over t >= from, for the keys
stats waves using "time" nooutput
tend = STATS_max
tz = tend - zoom
stats waves using (column("time") >= from ? column("z") : NaN) nooutput
zw = STATS_stddev
stats calm using (column("time") >= from ? column("z") : NaN) nooutput
zc = STATS_stddev
stats waves using (column("time") >= from ? column("theta")*rad2deg : NaN) nooutput
tw = STATS_stddev
stats calm using (column("time") >= from ? column("theta")*rad2deg : NaN) nooutput
tc = STATS_stddev
stats waves using (column("time") >= from ? column("wave_elevation") : NaN) nooutput
hs = 4*STATS_stddev

set terminal pngcairo size 1500,1100 font ",10" noenhanced
set output png
set grid
set key top right opaque box
set multiplot layout 3,2 title ttl

lw = 1.5
set xlabel "time [s]"
do for [panel=0:1] {
    if (panel == 0) { set xrange [0:tend] } else { set xrange [tz:tend] }
    set title (panel == 0 ? "Depth z (down is down)" : sprintf("Depth z, last %g s", zoom))
    set ylabel "z [m]"
    set yrange [*:*] reverse
    plot waves using "time":"z" with lines lw lw lc rgb "#1f77b4" \
             title sprintf("waves (std %.3f m)", zw), \
         calm using "time":"z" with lines lw lw+1 lc rgb "#d62728" \
             title sprintf("calm (std %.1g m)", zc)
    set yrange [*:*] noreverse
}
do for [panel=0:1] {
    if (panel == 0) { set xrange [0:tend] } else { set xrange [tz:tend] }
    set title (panel == 0 ? "Pitch theta (nose up positive)" : sprintf("Pitch theta, last %g s", zoom))
    set ylabel "theta [deg]"
    plot waves using "time":(column("theta")*rad2deg) with lines lw lw lc rgb "#1f77b4" \
             title sprintf("waves (std %.2f deg)", tw), \
         calm using "time":(column("theta")*rad2deg) with lines lw lw+1 lc rgb "#d62728" \
             title sprintf("calm (std %.1g deg)", tc)
}
do for [panel=0:1] {
    if (panel == 0) { set xrange [0:tend] } else { set xrange [tz:tend] }
    set title "Wave elevation above the vehicle (up positive)"
    set ylabel "zeta [m]"
    plot waves using "time":"wave_elevation" with lines lw 1 lc rgb "#2ca02c" \
             title sprintf("waves (4 std = %.3f m)", hs)
}
unset multiplot
