# plot_run.gp: one PNG summary of an fmurun result CSV (Debian gnuplot-nox, pngcairo).
#   gnuplot -e "csv='run.csv'; png='run.png'" plot_run.gp
# Columns are looked up by header name (SNAME: x north, y east, z down [m]; phi theta psi
# [rad]; U [m/s]; fins delta_r delta_s delta_b [rad], actual positions preferred as
# <name>_act or <name>_actual; propeller n [rev/s] or n_act); a missing column leaves its
# panel or curve out, so any FMU's CSV can be plotted.
if (!exists("csv")) { print "plot_run.gp: set csv='FILE.csv'"; exit status 2 }
if (!exists("png")) { png = csv[1:strlen(csv)-4] . ".png" }
# prefix: "component." to plot one component of an fmurun --system CSV
if (!exists("prefix")) { prefix = "" }

set datafile separator comma
hdr = system(sprintf("head -n 1 '%s' | tr -d '\\r\"'", csv))
if (strlen(hdr) == 0) { print "plot_run.gp: cannot read the header of ".csv; exit status 1 }
hdr2 = ",".hdr.","
has(n) = strstrt(hdr2, ",".prefix.n.",") > 0
col(n) = column(prefix.n)
# first present name among "a b c" (space separated), or ""
pick1(a) = has(a) ? a : ""
pick(list) = words(list) < 1 ? "" : has(word(list,1)) ? word(list,1) : \
             words(list) < 2 ? "" : has(word(list,2)) ? word(list,2) : \
             words(list) < 3 ? "" : has(word(list,3)) ? word(list,3) : ""
rad2deg = 180.0/pi

set terminal pngcairo size 1400,1500 font ",10" noenhanced
set output png
set key autotitle columnheader
set grid
set multiplot layout 3,2 title "fmurun: ".csv.(prefix ne "" ? " (".prefix[1:strlen(prefix)-1].")" : "") noenhanced

# An empty panel that says which columns were missing.
nodata(what) = sprintf("no %s in the CSV", what)

# ---- plan view: north up, so y (east) is the horizontal axis and x (north) the vertical ----
if (has("x") && has("y")) {
    set title "Plan view (north up: y east horizontal, x north vertical)"
    set xlabel "y east [m]"; set ylabel "x north [m]"
    set size ratio -1
    plot csv using (col("y")):(col("x")) with lines lw 2 title "track", \
         csv every ::0::0 using (col("y")):(col("x")) with points pt 7 ps 1.5 title "start"
    set size noratio
} else {
    set title "Plan view"; unset xlabel; unset ylabel
    set label 1 nodata("x / y") at graph 0.5,0.5 center
    set xrange [0:1]; set yrange [0:1]; plot 2 notitle
    unset label 1; set autoscale
}

# ---- depth, down is down ----
set xlabel "time [s]"
if (has("z")) {
    set title "Depth z (positive down)"; set ylabel "z [m]"
    set yrange [*:*] reverse
    plot csv using "time":(col("z")) with lines lw 2 title "z"
    set yrange [*:*] noreverse
} else {
    set title "Depth"; unset ylabel
    set label 1 nodata("z") at graph 0.5,0.5 center
    set xrange [0:1]; set yrange [0:1]; plot 2 notitle
    unset label 1; set autoscale
}

# ---- speed ----
spd = pick("U u")
if (spd ne "") {
    set title "Speed"; set ylabel "[m/s]"
    plot csv using "time":(col(spd)) with lines lw 2 title spd
} else {
    set title "Speed"; unset ylabel
    set label 1 nodata("U / u") at graph 0.5,0.5 center
    set xrange [0:1]; set yrange [0:1]; plot 2 notitle
    unset label 1; set autoscale
}

# ---- attitude in degrees ----
# psi is unwrapped (a turning vehicle's heading would jump by 360 deg at +-180).
if (has("phi") || has("theta") || has("psi")) {
    set title "Attitude (psi unwrapped)"; set ylabel "[deg]"
    cmd = ""
    if (has("phi")) { cmd = cmd . ", csv using 'time':(col('phi')*rad2deg) with lines lw 2 title 'phi'" }
    if (has("theta")) { cmd = cmd . ", csv using 'time':(col('theta')*rad2deg) with lines lw 2 title 'theta'" }
    if (has("psi")) { cmd = cmd . ", csv using 'time':(d_ = col('psi') - prev_, prev_ = col('psi'), " . \
        "off_ = off_ + (d_ > pi ? -2*pi : (d_ < -pi ? 2*pi : 0)), (col('psi') + off_)*rad2deg) with lines lw 2 title 'psi'" }
    prev_ = 0; off_ = 0
    eval "plot " . cmd[3:strlen(cmd)]
} else {
    set title "Attitude"; unset ylabel
    set label 1 nodata("phi / theta / psi") at graph 0.5,0.5 center
    set xrange [0:1]; set yrange [0:1]; plot 2 notitle
    unset label 1; set autoscale
}

# ---- fin angles (actual positions when the FMU outputs them) in degrees ----
fr = pick("delta_r_act delta_r_actual delta_r")
fs = pick("delta_s_act delta_s_actual delta_s")
fb = pick("delta_b_act delta_b_actual delta_b")
fins = fr." ".fs." ".fb
if (words(fins) > 0) {
    set title "Fin angles"; set ylabel "[deg]"
    plot for [f in fins] csv using "time":(col(f)*rad2deg) with lines lw 2 title f
} else {
    set title "Fin angles"; unset ylabel
    set label 1 nodata("delta_r / delta_s / delta_b") at graph 0.5,0.5 center
    set xrange [0:1]; set yrange [0:1]; plot 2 notitle
    unset label 1; set autoscale
}

# ---- propeller speed in rpm (n is in rev/s) ----
np = pick("n_act n_actual n")
if (np ne "") {
    set title "Propeller speed"; set ylabel "[rpm]"
    plot csv using "time":(col(np)*60.0) with lines lw 2 title np
} else {
    set title "Propeller speed"; unset ylabel
    set label 1 nodata("n") at graph 0.5,0.5 center
    set xrange [0:1]; set yrange [0:1]; plot 2 notitle
    unset label 1; set autoscale
}

unset multiplot
set output
