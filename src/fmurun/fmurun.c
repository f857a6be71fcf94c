/* fmurun: run an FMI 2.0 or FMI 3.0 FMU from the command line (see usage()). The work
 * is done by libfmurun (lib/); this file only reads options and, with --plot, hands the
 * result to gnuplot. getopt_long is glibc's, or mingw-w64's on Windows. */
#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fr_run.h"
#include "fr_sweep.h"
#include "fr_system.h"
#include "port.h"

#ifndef FMURUN_VERSION
#define FMURUN_VERSION "unknown"
#endif

/* Set by Ctrl-C, SIGTERM or SIGHUP (port_catch_interrupts) so the run stops at the next
 * communication point and the temporary folder is removed; the one global a signal
 * handler needs. A second signal kills as usual. */
static volatile sig_atomic_t g_interrupted;

static void on_signal(int sig)
{
    (void)sig;
    g_interrupted = 1;
}

static void usage(FILE *f)
{
    fputs(
        "Usage: fmurun [options] MODEL.fmu|MODEL_DIR\n"
        "       fmurun --system FILE.ssd|FILE.ssp [options]\n"
        "       fmurun --sweep TABLE.csv [--jobs N] [--output-dir DIR] [--rows A-B] [--no-timing]\n"
        "              [options] MODEL.fmu|DIR\n"
        "\n"
        "Runs an FMI 2.0 or FMI 3.0 FMU (any vendor's; the version is the modelDescription's\n"
        "fmiVersion) from start to stop time and writes its outputs as CSV. A .fmu is unpacked\n"
        "into a private temporary folder that is removed afterwards; an unpacked FMU folder is\n"
        "used in place. The fmi2 names below stand for their FMI 3.0 counterparts.\n"
        "\n"
        "Options:\n"
        "  --start T            start time [s] (default: DefaultExperiment, else 0)\n"
        "  --stop T             stop time [s] (default: DefaultExperiment, else start + 1)\n"
        "  --step H             communication step [s] (default: DefaultExperiment stepSize,\n"
        "                       else (stop - start)/500); points are t_k = start + k*H exactly\n"
        "  --tolerance TOL      relative tolerance for fmi2SetupExperiment (default:\n"
        "                       DefaultExperiment, else undefined)\n"
        "  --set NAME=VALUE     set a parameter, input or start value before the run\n"
        "                       (repeatable). Reals may carry the variable's unit or one of its\n"
        "                       display units: --set delta_r=15deg --set n=1500rpm\n"
        "                       --set 'u0=0.5 m/s'. Booleans: true/false/1/0.\n"
        "  --input FILE.csv     scripted inputs: header = time column, then variable names\n"
        "                       (\"NAME [UNIT]\" for a column in a display unit); continuous\n"
        "                       Real inputs are interpolated linearly, discrete ones held; two\n"
        "                       rows with the same time are an event: the later row applies\n"
        "  --output FILE.csv    result file (default: standard output); rows are written as\n"
        "                       computed, at full precision (%.17g)\n"
        "  --output-vars A,B,C  write these variables (default: every output)\n"
        "  --log-fmi-calls      print every fmi2/fmi3 call with its arguments and status\n"
        "  --fmu-logging        instantiate with loggingOn=true (the FMU's debug messages)\n"
        "  --instance-name N    instanceName for fmi2Instantiate (default: modelIdentifier)\n"
        "  --plot FILE.png      plot the run with gnuplot (needs --output and gnuplot on PATH;\n"
        "                       on Debian: apt-get install gnuplot-nox, on Windows gnuplot.exe\n"
        "                       from gnuplot.info); with --system it plots the component\n"
        "                       named by --plot-component\n"
        "  --plot-component C   with --system and --plot: the component to plot (default vehicle)\n"
        "  --system FILE        run a system of FMUs instead of one FMU: an SSP .ssp archive\n"
        "                       (SystemStructure.ssd + resources/*.fmu), a SystemStructure.ssd\n"
        "                       (FMU sources relative to it) or an unpacked .ssp folder. Start,\n"
        "                       stop and step default to the .ssd's DefaultExperiment and its\n"
        "                       OSP base step (osp:FixedStepAlgorithm baseStepSize). --set and\n"
        "                       --output-vars name variables as COMPONENT.NAME; the CSV has time\n"
        "                       and every connected connector as COMPONENT.CONNECTOR (default)\n"
        "  --master ALGORITHM   with --system: jacobi (default; all components read the outputs\n"
        "                       at t, then all step) or gauss-seidel (components step one after\n"
        "                       another, sources first; a loop starts at the component listed\n"
        "                       first in the .ssd; later ones get the earlier ones' outputs at\n"
        "                       t+step)\n",
        f);
    fputs(
        "  --sweep TABLE.csv    batch runs: one run per row of TABLE.csv, whose header names\n"
        "                       the parameters/start values/inputs to set (\"NAME [UNIT]\" for a\n"
        "                       column in a display unit; cells may also carry a unit like\n"
        "                       --set: 10deg). The FMU is unpacked and loaded once; each row gets\n"
        "                       its own instance. --set applies to every row, a column replaces\n"
        "                       the --set of its variable; --start/--stop/--step/--tolerance,\n"
        "                       --input (the same for every row) and --output-vars apply to all.\n"
        "                       Row R (R = 1 for the first line after the header) writes\n"
        "                       DIR/run_R.csv, the same file a single run with those --set\n"
        "                       values writes; DIR/summary.csv has per row: row, status,\n"
        "                       exit_code, end_time, wall_time_s, the final value of every\n"
        "                       output column, message. Every line a run logs starts with\n"
        "                       \"[run_R] \" (its instance is named MODEL#R); the last line says\n"
        "                       \"N runs: K ok, M failed\". Exit 0 only if every row completed\n"
        "  --jobs N             with --sweep: N worker threads, 1..64 (default: one per\n"
        "                       processor); each takes the next row from a shared queue\n"
        "  --output-dir DIR     with --sweep: where the CSVs go (default sweep_out; created)\n"
        "  --rows A-B           with --sweep: run only rows A to B (or --rows A: row A) of the\n"
        "                       table, numbered as in the whole table (run_A.csv ... run_B.csv,\n"
        "                       summary lines A..B), so that parts of one table run apart give\n"
        "                       the files of one sweep\n"
        "  --no-timing          with --sweep: summary.csv without its wall_time_s column, so a\n"
        "                       summary is the same bytes every time (and merged parts equal it)\n"
        "  --me, --interface me|cs\n"
        "                       run the FMU's Model Exchange interface (also of an FMU that\n"
        "                       offers Model Exchange only; same binary) with\n"
        "                       fmurun's own fixed-step integrator, step = --step on the same\n"
        "                       grid: continuous inputs at every stage time, steps cut at time\n"
        "                       events and input jumps, state events handled at the step end,\n"
        "                       event mode whenever fmi2CompletedIntegratorStep asks for it\n"
        "                       (default --interface cs: co-simulation, fmi2DoStep)\n"
        "  --integrator rk4|euler\n"
        "                       with --me: classical 4th-order Runge-Kutta (default) or\n"
        "                       explicit Euler\n"
        "  --help, --version\n"
        "\n",
        f);
    fputs(
        "Messages of the FMU are printed as \"[instance] status category: message\" on stderr.\n"
        "\n"
        "Exit status: 0 the run reached the stop time; 1 the FMU failed or stopped early\n"
        "(fmi2Discard, fmi2Error, fmi2Fatal; the CSV holds every row computed) or the plot\n"
        "failed, or a signal (Ctrl-C) stopped it; 2 bad usage or a feature not available;\n"
        "3 the FMU, its modelDescription.xml, its binary or an input file was rejected (with\n"
        "--system also: the .ssd/.ssp, or a component that does not match its declaration).\n"
        "With --sweep: 0 every row completed; 1 a row failed (see the summary); 2 bad usage or\n"
        "a bad table (nothing ran); 3 the FMU, the input file or the output folder was rejected.\n",
        f);
}

static int parse_time(const char *opt, const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno == ERANGE || !isfinite(v)) {
        fprintf(stderr, "fmurun: %s: '%s' is not a finite number\n", opt, s);
        return -1;
    }
    *out = v;
    return 0;
}

/* True if path names a file this process can read. */
static bool readable(const char *path)
{
    FILE *f = port_fopen(path, "rb");
    if (f) fclose(f);
    return f != NULL;
}

/* The gnuplot script: $FMURUN_PLOT_SCRIPT, else <bin>/../share/fmurun/plot_run.gp, else
 * the source tree's copy. Returns a malloc'd path or NULL. */
static char *find_plot_script(void)
{
    const char *env = getenv("FMURUN_PLOT_SCRIPT");
    if (env && *env) return readable(env) ? strdup(env) : NULL;
    char exe[PORT_PATH_MAX];
    if (port_exe_path(exe, sizeof exe) == 0) {
        char *slash = strrchr(exe, '/');
        if (slash) {
            *slash = '\0';
            char cand[PORT_PATH_MAX + 64];
            snprintf(cand, sizeof cand, "%s/../share/fmurun/plot_run.gp", exe);
            if (readable(cand)) return strdup(cand);
        }
    }
#ifdef FMURUN_PLOT_SCRIPT_SOURCE
    if (readable(FMURUN_PLOT_SCRIPT_SOURCE)) return strdup(FMURUN_PLOT_SCRIPT_SOURCE);
#endif
    return NULL;
}

/* Appends s as a gnuplot single-quoted string ('' stands for a quote). */
static size_t gp_quote(char *buf, size_t size, size_t used, const char *s)
{
    if (used < size) buf[used] = '\'';
    used++;
    for (; *s; s++) {
        if (*s == '\'') {
            if (used < size) buf[used] = '\'';
            used++;
        }
        if (used < size) buf[used] = *s;
        used++;
    }
    if (used < size) buf[used] = '\'';
    used++;
    return used;
}

/* Plots csv into png; prefix ("" or "component.") selects one component of a system CSV. */
static int run_gnuplot(const char *script, const char *csv, const char *png, const char *prefix)
{
    size_t size = strlen(csv) * 2 + strlen(png) * 2 + strlen(prefix) * 2 + 64;
    char *expr = malloc(size);
    if (!expr) return -1;
    size_t used = (size_t)snprintf(expr, size, "csv=");
    used = gp_quote(expr, size, used, csv);
    used += (size_t)snprintf(expr + used, size - used, "; png=");
    used = gp_quote(expr, size, used, png);
    used += (size_t)snprintf(expr + used, used < size ? size - used : 0, "; prefix=");
    used = gp_quote(expr, size, used, prefix);
    if (used >= size) {
        free(expr);
        return -1;
    }
    expr[used] = '\0';
    const char *const args[] = {"gnuplot", "-e", expr, script, NULL};
    int status = port_spawn_wait(args);
    free(expr);
    return status == 0 ? 0 : -1;
}

/* Reads --rows A-B or --rows A (whole numbers from 1, A <= B) into *first, *last. */
static int parse_rows(const char *text, size_t *first, size_t *last)
{
    char *end;
    errno = 0;
    unsigned long long a = strtoull(text, &end, 10), b = a;
    int ok = isdigit((unsigned char)text[0]) && errno != ERANGE;
    if (ok && *end == '-') {
        const char *second = end + 1;
        b = strtoull(second, &end, 10);
        ok = isdigit((unsigned char)*second) && errno != ERANGE;
    }
    if (!ok || *end || a < 1 || b < a || b > SIZE_MAX) {
        fprintf(stderr, "fmurun: --rows '%s': expected A-B or A, whole row numbers from 1 with A <= B\n", text);
        return -1;
    }
    *first = (size_t)a;
    *last = (size_t)b;
    return 0;
}

/* The --sweep options and what they exclude; *jobs gets the thread count. */
static int sweep_check(const char *table, const char *jobs_text, const char *output_dir, const char *rows_text,
                       bool no_timing, const fr_run_options *opt, const char *plot, const char *system_file,
                       unsigned *jobs)
{
    if (!table) {
        const char *alone = jobs_text    ? "--jobs"
                            : output_dir ? "--output-dir"
                            : rows_text  ? "--rows"
                            : no_timing  ? "--no-timing"
                                         : NULL;
        if (alone) fprintf(stderr, "fmurun: %s needs --sweep TABLE.csv\n", alone);
        return alone ? -1 : 0;
    }
    const char *bad = system_file ? "--system" : plot ? "--plot" : opt->output_path ? "--output (use --output-dir)" : NULL;
    if (bad) {
        fprintf(stderr, "fmurun: --sweep cannot be combined with %s\n", bad);
        return -1;
    }
    *jobs = fr_sweep_default_jobs();
    if (jobs_text) {
        char *end;
        errno = 0;
        long n = strtol(jobs_text, &end, 10);
        if (end == jobs_text || *end || errno == ERANGE || n < 1 || n > FR_SWEEP_MAX_JOBS) {
            fprintf(stderr, "fmurun: --jobs '%s': expected a whole number of threads from 1 to %d\n", jobs_text,
                    FR_SWEEP_MAX_JOBS);
            return -1;
        }
        *jobs = (unsigned)n;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (port_utf8_args(&argc, &argv) != 0) {
        fputs("fmurun: cannot read the command line\n", stderr);
        return FR_EXIT_USAGE;
    }
    enum {
        O_START = 256, O_STOP, O_STEP, O_TOL, O_SET, O_INPUT, O_OUTPUT, O_VARS, O_LOGCALLS, O_FMULOG, O_NAME,
        O_PLOT, O_PLOT_COMPONENT, O_SYSTEM, O_MASTER, O_SWEEP, O_JOBS, O_OUTPUT_DIR, O_HELP, O_VERSION,
        O_ME, O_INTERFACE, O_INTEGRATOR, O_ROWS, O_NO_TIMING
    };
    static const struct option longopts[] = {
        {"start", required_argument, NULL, O_START},
        {"stop", required_argument, NULL, O_STOP},
        {"step", required_argument, NULL, O_STEP},
        {"tolerance", required_argument, NULL, O_TOL},
        {"set", required_argument, NULL, O_SET},
        {"input", required_argument, NULL, O_INPUT},
        {"output", required_argument, NULL, O_OUTPUT},
        {"output-vars", required_argument, NULL, O_VARS},
        {"log-fmi-calls", no_argument, NULL, O_LOGCALLS},
        {"fmu-logging", no_argument, NULL, O_FMULOG},
        {"instance-name", required_argument, NULL, O_NAME},
        {"plot", required_argument, NULL, O_PLOT},
        {"plot-component", required_argument, NULL, O_PLOT_COMPONENT},
        {"system", required_argument, NULL, O_SYSTEM},
        {"master", required_argument, NULL, O_MASTER},
        {"sweep", required_argument, NULL, O_SWEEP},
        {"jobs", required_argument, NULL, O_JOBS},
        {"output-dir", required_argument, NULL, O_OUTPUT_DIR},
        {"rows", required_argument, NULL, O_ROWS},
        {"no-timing", no_argument, NULL, O_NO_TIMING},
        {"me", no_argument, NULL, O_ME},
        {"interface", required_argument, NULL, O_INTERFACE},
        {"integrator", required_argument, NULL, O_INTEGRATOR},
        {"help", no_argument, NULL, O_HELP},
        {"version", no_argument, NULL, O_VERSION},
        {NULL, 0, NULL, 0},
    };
    fr_run_options opt = fr_run_defaults();
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    const char *plot = NULL, *system_file = NULL, *master = NULL, *plot_component = "vehicle";
    const char *sweep_table = NULL, *output_dir = NULL, *jobs_text = NULL, *integrator = NULL, *rows_text = NULL;
    bool no_timing = false;
    if (!sets) {
        fputs("fmurun: out of memory\n", stderr);
        return FR_EXIT_SIM_FAILED;
    }
    int c;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":", longopts, NULL)) != -1) {
        int bad = 0;
        switch (c) {
        case O_START: bad = parse_time("--start", optarg, &opt.start); opt.has_start = true; break;
        case O_STOP: bad = parse_time("--stop", optarg, &opt.stop); opt.has_stop = true; break;
        case O_STEP: bad = parse_time("--step", optarg, &opt.step); opt.has_step = true; break;
        case O_TOL: bad = parse_time("--tolerance", optarg, &opt.tolerance); opt.has_tolerance = true; break;
        case O_SET: sets[opt.n_sets++] = optarg; break;
        case O_INPUT: opt.input_path = optarg; break;
        case O_OUTPUT: opt.output_path = optarg; break;
        case O_VARS: opt.output_vars = optarg; break;
        case O_LOGCALLS: opt.log_fmi_calls = true; break;
        case O_FMULOG: opt.fmu_logging = true; break;
        case O_NAME: opt.instance_name = optarg; break;
        case O_PLOT: plot = optarg; break;
        case O_PLOT_COMPONENT: plot_component = optarg; break;
        case O_SYSTEM: system_file = optarg; break;
        case O_MASTER: master = optarg; break;
        case O_SWEEP: sweep_table = optarg; break;
        case O_JOBS: jobs_text = optarg; break;
        case O_OUTPUT_DIR: output_dir = optarg; break;
        case O_ROWS: rows_text = optarg; break;
        case O_NO_TIMING: no_timing = true; break;
        case O_ME: opt.model_exchange = true; break;
        case O_INTERFACE:
            if (strcmp(optarg, "me") == 0 || strcmp(optarg, "cs") == 0) {
                opt.model_exchange = optarg[0] == 'm';
            } else {
                fprintf(stderr, "fmurun: --interface '%s': expected me or cs\n", optarg);
                bad = 1;
            }
            break;
        case O_INTEGRATOR:
            if (strcmp(optarg, "rk4") == 0 || strcmp(optarg, "euler") == 0) {
                integrator = optarg;
                opt.euler = optarg[0] == 'e';
            } else {
                fprintf(stderr, "fmurun: --integrator '%s': expected rk4 or euler\n", optarg);
                bad = 1;
            }
            break;
        case O_HELP: usage(stdout); free(sets); return FR_EXIT_OK;
        case O_VERSION: printf("fmurun %s (FMI 2.0 and FMI 3.0 host)\n", FMURUN_VERSION); free(sets); return FR_EXIT_OK;
        case ':':
            fprintf(stderr, "fmurun: option '%s' needs a value\n", argv[optind - 1]);
            bad = 1;
            break;
        default:
            fprintf(stderr, "fmurun: unknown option '%s' (see fmurun --help)\n", argv[optind - 1]);
            bad = 1;
            break;
        }
        if (bad) {
            free(sets);
            return FR_EXIT_USAGE;
        }
    }
    opt.sets = sets;
    int npos = argc - optind;
    if ((opt.model_exchange && system_file) || (integrator && !opt.model_exchange)) {
        fputs(opt.model_exchange ? "fmurun: --me runs a single FMU, not a --system\n"
                                 : "fmurun: --integrator needs --me (co-simulation FMUs integrate themselves)\n",
              stderr);
        free(sets);
        return FR_EXIT_USAGE;
    }
    fr_system_options sys = fr_system_defaults();
    if (master && !system_file) {
        fputs("fmurun: --master needs --system (a single FMU has no master algorithm)\n", stderr);
        free(sets);
        return FR_EXIT_USAGE;
    }
    if (master && fr_master_parse(master, &sys.master) != 0) {
        fprintf(stderr, "fmurun: --master '%s': expected jacobi or gauss-seidel\n", master);
        free(sets);
        return FR_EXIT_USAGE;
    }
    unsigned jobs = 0;
    size_t first_row = 0, last_row = 0;
    if (sweep_check(sweep_table, jobs_text, output_dir, rows_text, no_timing, &opt, plot, system_file, &jobs) != 0 ||
        (rows_text && parse_rows(rows_text, &first_row, &last_row) != 0)) {
        free(sets);
        return FR_EXIT_USAGE;
    }
    if (system_file) {
        const char *bad = npos > 0 ? "an FMU argument" : NULL;
        if (bad) {
            fprintf(stderr, "fmurun: --system cannot be combined with %s\n", bad);
            free(sets);
            return FR_EXIT_USAGE;
        }
    }
    if (!system_file && npos != 1) {
        fprintf(stderr, npos == 0 ? "fmurun: no FMU given (see fmurun --help)\n"
                                  : "fmurun: exactly one FMU expected (see fmurun --help)\n");
        free(sets);
        return FR_EXIT_USAGE;
    }
    char *script = NULL;
    if (plot) {
        if (!opt.output_path || strcmp(opt.output_path, "-") == 0) {
            fputs("fmurun: --plot needs --output FILE.csv (the plot is made from that file)\n", stderr);
            free(sets);
            return FR_EXIT_USAGE;
        }
        if (!port_on_path("gnuplot")) {
            fputs(PORT_WINDOWS ? "fmurun: --plot: gnuplot is not on PATH (install gnuplot for Windows, "
                                 "http://www.gnuplot.info, and add its bin folder to PATH)\n"
                               : "fmurun: --plot: gnuplot is not on PATH (on Debian: apt-get install gnuplot-nox)\n",
                  stderr);
            free(sets);
            return FR_EXIT_USAGE;
        }
        script = find_plot_script();
        if (!script) {
            fputs("fmurun: --plot: cannot find plot_run.gp (set FMURUN_PLOT_SCRIPT to its path)\n", stderr);
            free(sets);
            return FR_EXIT_USAGE;
        }
    }
    port_catch_interrupts(on_signal);
    opt.interrupted = &g_interrupted;
    fr_error err;
    fr_error_clear(&err);
    fr_run_result res;
    int code;
    if (sweep_table) {
        fr_sweep_options so = fr_sweep_defaults();
        so.run = opt;
        so.table_path = sweep_table;
        so.output_dir = output_dir;
        so.jobs = jobs;
        so.first_row = first_row;
        so.last_row = last_row;
        so.no_timing = no_timing;
        fr_sweep_result sr;
        code = fr_sweep_path(argv[optind], &so, &sr, &err);
        /* after the runs the sweep has printed its "N runs: ..." line */
        if (code != FR_EXIT_OK && sr.rows == 0) fprintf(stderr, "fmurun: %s\n", err.msg);
        free(sets);
        return code;
    }
    if (system_file) {
        sys.run = opt;
        code = fr_system_run_path(system_file, &sys, &res, &err);
    } else {
        code = fr_run_path(argv[optind], &opt, &res, &err);
    }
    if (code != FR_EXIT_OK) fprintf(stderr, "fmurun: %s\n", err.msg);
    if (code != FR_EXIT_OK && (code == FR_EXIT_SIM_FAILED && res.rows > 0) && opt.output_path)
        fprintf(stderr, "fmurun: %lu rows up to t=%.17g are in %s\n", res.rows, res.end_time, opt.output_path);
    if (script && (code == FR_EXIT_OK || (code == FR_EXIT_SIM_FAILED && res.rows > 0))) {
        char prefix[256] = "";
        if (system_file) snprintf(prefix, sizeof prefix, "%s.", plot_component);
        if (run_gnuplot(script, opt.output_path, plot, prefix) != 0) {
            fprintf(stderr, "fmurun: gnuplot could not plot %s into %s\n", opt.output_path, plot);
            if (code == FR_EXIT_OK) code = FR_EXIT_SIM_FAILED;
        }
    }
    free(script);
    free(sets);
    return code;
}
