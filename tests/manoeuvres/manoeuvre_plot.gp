# manoeuvre_plot.gp: the figure sheet of one manoeuvre (Debian gnuplot-nox, pngcairo).
#   gnuplot -e "csv='RUN.plain.csv'; png='RUN_figures.png'; kind='turning'; \
#               figs='RUN_figures.gp'; ttl='...'" manoeuvre_plot.gp
# kind: turning | zigzag-h | zigzag-v | depth | survey (survey also wants wpfile='x,y,z CSV'
# and radius=R; zig-zags want angle=DEG). csv has the single-FMU names (x, y, psi, ...;
# autopilot outputs as ap_NAME), as written by `manoeuvre_figures plain`. figs holds the
# figures as gnuplot variables fig_NAME (manoeuvre_figures --gp).
if (!exists("csv") || !exists("png") || !exists("kind")) { print "manoeuvre_plot.gp: set csv, png and kind"; exit status 2 }
if (!exists("ttl")) { ttl = kind }
if (exists("figs")) { load figs }
set datafile separator comma
set terminal pngcairo size 1400,700 font ",10" noenhanced
set output png
set key autotitle columnheader
set grid
r2d = 180.0/pi
set multiplot layout 1,2 title ttl

if (kind eq "turning") {
    set title sprintf("Plan view: advance %.2f m, transfer %.2f m, tactical diameter %.2f m, steady diameter %.2f m", \
        fig_advance, fig_transfer, fig_tactical_diameter, fig_steady_diameter)
    set xlabel "y east [m]"; set ylabel "x north [m]"
    set size ratio -1
    set label 1 "90 deg" at fig_y_90, fig_x_90 point pt 7 ps 1.5 offset 1,0
    set label 2 "180 deg" at fig_y_180, fig_x_180 point pt 5 ps 1.5 offset 1,0
    set label 3 "centre" at fig_centre_y, fig_centre_x point pt 2 ps 2 offset 1,0
    plot csv using "y":"x" with lines lw 2 title "track"
    unset label 1; unset label 2; unset label 3
    set size noratio
    set title sprintf("Steady: rate %.2f deg/s, speed %.3f m/s (loss %.1f %%), roll %.2f deg", \
        fig_steady_rate, fig_steady_speed, fig_speed_loss, fig_steady_roll)
    set xlabel "time [s]"; set ylabel "[deg/s], [m/s x 10]"
    plot csv using "time":(column("r")*r2d) with lines lw 2 title "r [deg/s]", \
         csv using "time":(column("U")*10) with lines lw 2 title "U x 10 [m/s]", \
         csv using "time":(column("delta_r")*r2d) with lines lw 2 title "delta_r [deg]"
}

if (kind eq "zigzag-h" || kind eq "zigzag-v") {
    ang = kind eq "zigzag-h" ? "psi" : "theta"
    fin = kind eq "zigzag-h" ? "delta_r" : "delta_s"
    set title sprintf("%s: overshoots %.2f / %.2f deg, initial time %.2f s, period %.2f s", \
        kind eq "zigzag-h" ? "Heading and rudder" : "Pitch and stern plane", \
        fig_overshoot_1, fig_overshoot_2, fig_initial_time, fig_period)
    set xlabel "time [s]"; set ylabel "[deg]"
    if (!exists("angle")) { angle = 0 }
    plot csv using "time":(column(ang)*r2d - fig_reference_angle) with lines lw 2 title ang." - reference", \
         csv using "time":((column(fin))*r2d - fig_neutral_fin) with lines lw 2 title fin." - neutral", \
         angle with lines dt 2 lc rgb "gray" title "+- angle", -angle with lines dt 2 lc rgb "gray" notitle
    set title kind eq "zigzag-h" ? "Track (depth held)" : "Depth (heading held)"
    if (kind eq "zigzag-h") {
        set xlabel "y east [m]"; set ylabel "x north [m]"
        plot csv using "y":"x" with lines lw 2 title "track"
    } else {
        set xlabel "x north [m]"; set ylabel "z [m]"; set yrange [*:*] reverse
        plot csv using "x":"z" with lines lw 2 title "depth"
        set yrange [*:*] noreverse
    }
}

if (kind eq "depth") {
    set title sprintf("Depth: rise %.2f s, overshoot %.3f m, settling (0.1 m) %.2f s", \
        fig_rise_time, fig_overshoot, fig_settling_time_0_1m)
    set xlabel "time [s]"; set ylabel "z [m]"; set yrange [*:*] reverse
    plot csv using "time":"z" with lines lw 2 title "z", csv using "time":"ap_z_ref" with lines dt 2 lw 2 title "z_ref"
    set yrange [*:*] noreverse
    set title "Pitch and stern plane"; set ylabel "[deg]"
    plot csv using "time":(column("theta")*r2d) with lines lw 2 title "theta", \
         csv using "time":(column("ap_theta_ref")*r2d) with lines dt 2 lw 2 title "theta_ref", \
         csv using "time":(column("delta_s")*r2d) with lines lw 2 title "delta_s"
}

if (kind eq "survey") {
    set title sprintf("Survey: %d of %d waypoints within %.1f m, worst closest %.2f m", \
        fig_waypoints_reached, fig_waypoints, radius, fig_worst_closest)
    set xlabel "y east [m]"; set ylabel "x north [m]"
    set size ratio -1
    plot csv using "y":"x" with lines lw 2 title "track", \
         wpfile using 2:1 with points pt 7 ps 1.2 title "waypoints", \
         wpfile using 2:1:(radius) with circles lc rgb "gray" title "acceptance radius"
    set size noratio
    set title sprintf("Cross-track (max %.2f m on the legs) and depth", fig_cross_track_max)
    set xlabel "time [s]"; set ylabel "[m]"
    plot csv using "time":"ap_cross_track" with lines lw 2 title "cross_track", \
         csv using "time":"z" with lines lw 2 title "z", \
         csv using "time":"ap_active_waypoint" with steps lw 1 title "active waypoint"
}

unset multiplot
set output
