#!/usr/bin/env python3
"""A sweep table run on a Dask cluster: fmurun --sweep --rows A-B per task, one merged sweep.

    python3 dask_sweep.py --fmurun FMURUN --table TABLE.csv --fmu MODEL.fmu --output-dir DIR
        (--local-workers N | --scheduler HOST:PORT) [--rows-per-task K] [--jobs J]
        [-- FMURUN_OPTIONS...]

The table is cut into parts of K rows (default 1). Each part is one Dask task that runs
`fmurun --sweep TABLE --rows A-B --jobs J --output-dir SCRATCH FMURUN_OPTIONS MODEL.fmu`
in a private scratch folder of its worker and returns the files it wrote. The client
writes them, and sweep_merge.py's merge makes DIR/run_R.csv and DIR/summary.csv: the files
of a single `fmurun --sweep TABLE FMURUN_OPTIONS MODEL.fmu --output-dir DIR`.

The table and the FMU are sent to the workers (scattered to every worker once), so the
workers need only fmurun at the path given and no shared file system; a file named in
FMURUN_OPTIONS (--input) must exist at that path on every worker.

A worker that dies while it runs a task loses nothing: its files are returned only when
the task ends, and Dask runs the task again on another worker (up to the scheduler's
distributed.scheduler.allowed-failures times, --allowed-failures for a local cluster).
A part that still does not complete is reported: its rows are "not run" lines of the
summary, with the reason, and the exit status is 1. Exit status as fmurun --sweep: 0 every
row completed, 1 a row failed or was not run, 2 bad usage.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.dont_write_bytecode = True  # no __pycache__ beside the scripts (a source tree, share/)
import sweep_merge  # noqa: E402  (beside this file)


def parts_of(n_rows, per_task):
    """The row ranges (first, last), 1-based and inclusive, that cover 1..n_rows."""
    return [(a, min(a + per_task - 1, n_rows)) for a in range(1, n_rows + 1, per_task)]


def run_part(first, last, table, fmu, fmu_name, fmurun, fmurun_args, jobs, scratch):
    """One task: fmurun on rows first..last in a private folder. Returns the part's
    fmurun exit status and log, and the bytes of its summary.csv and run_R.csv files."""
    work = tempfile.mkdtemp(prefix='sweep_rows_%d-%d_' % (first, last), dir=scratch)
    try:
        table_path, fmu_path, out = (os.path.join(work, n) for n in ('table.csv', fmu_name, 'out'))
        with open(table_path, 'wb') as f:
            f.write(table)
        with open(fmu_path, 'wb') as f:
            f.write(fmu)
        cmd = [fmurun, '--sweep', table_path, '--rows', '%d-%d' % (first, last), '--jobs', str(jobs),
               '--output-dir', out] + list(fmurun_args) + [fmu_path]
        # fmurun ends with its worker (a worker killed mid-task leaves no run behind)
        setpriv = shutil.which('setpriv')
        if setpriv:
            cmd = [setpriv, '--pdeathsig', 'KILL', '--'] + cmd
        proc = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              check=False)
        log = proc.stderr.decode(errors='replace')
        if proc.returncode not in (0, 1):  # 2, 3: nothing ran, and a retry would not change that
            sys.stderr.write(log)
            last_line = ([ln for ln in log.splitlines() if ln.strip()] or ['(no message)'])[-1]
            raise RuntimeError('fmurun exited with %d: %s' % (proc.returncode, last_line))
        files = {}
        for name in os.listdir(out):
            with open(os.path.join(out, name), 'rb') as f:
                files[name] = f.read()
        return {'code': proc.returncode, 'log': log, 'files': files}
    finally:
        shutil.rmtree(work, ignore_errors=True)


def write_part(parts_dir, first, last, files):
    """A returned part as a folder, as fmurun --rows wrote it on the worker."""
    d = os.path.join(parts_dir, 'rows_%d-%d' % (first, last))
    os.makedirs(d)
    for name, data in files.items():
        with open(os.path.join(d, name), 'wb') as f:
            f.write(data)
    return d


def sweep(client, args, fmurun_args):
    """Runs every part on client and merges them into args.output_dir; returns the exit status."""
    with open(args.table, 'rb') as f:
        table = f.read()
    with open(args.fmu, 'rb') as f:
        fmu = f.read()
    n_rows = sweep_merge.table_rows(args.table)
    ranges = parts_of(n_rows, args.rows_per_task)
    from concurrent.futures import CancelledError
    from dask.distributed import as_completed

    table_f, fmu_f = client.scatter([table, fmu], broadcast=True)

    def submit(a, b, attempt):
        # First with the table and the FMU scattered to every worker. A task whose scattered
        # inputs were lost with a dying worker is cancelled, not retried, by the scheduler: it
        # is submitted again here carrying the inputs itself (a KilledWorker is not: that is
        # the scheduler's own allowed-failures decision).
        key = 'rows_%d-%d' % (a, b) + ('' if attempt == 0 else '_again%d' % attempt)
        t, f = (table_f, fmu_f) if attempt == 0 else (table, fmu)
        return client.submit(run_part, a, b, t, f, os.path.basename(args.fmu), args.fmurun,
                             fmurun_args, args.jobs, args.scratch, key=key, pure=False)

    futures = {submit(a, b, 0): (a, b, 0) for a, b in ranges}
    parts_dir = os.path.join(args.output_dir, '.parts')
    shutil.rmtree(parts_dir, ignore_errors=True)
    os.makedirs(parts_dir)
    parts, why = {}, {}
    pending = as_completed(list(futures))
    for fut in pending:
        a, b, attempt = futures[fut]
        try:
            res = fut.result()
        except CancelledError as e:
            if attempt < 3:
                print('dask_sweep: rows %d-%d: cancelled (inputs lost with a worker); submitted '
                      'again' % (a, b), file=sys.stderr)
                again = submit(a, b, attempt + 1)
                futures[again] = (a, b, attempt + 1)
                pending.add(again)
                continue
            msg = 'rows %d-%d: task failed: %s: %s' % (a, b, type(e).__name__, e)
            print('dask_sweep: %s' % msg, file=sys.stderr)
            why.update({r: msg for r in range(a, b + 1)})
            continue
        except Exception as e:  # the task's error, or KilledWorker: the part is reported
            first_line = (str(e).strip().splitlines() or [''])[0]
            msg = 'rows %d-%d: task failed: %s: %s' % (a, b, type(e).__name__, first_line)
            print('dask_sweep: %s' % msg, file=sys.stderr)
            why.update({r: msg for r in range(a, b + 1)})
            continue
        sys.stderr.write(res['log'])
        d = write_part(parts_dir, a, b, res['files'])
        if 'summary.csv' in res['files']:
            parts[d] = sweep_merge.read_summary(d)
    if not parts:
        shutil.rmtree(parts_dir)
        print('dask_sweep: no part completed', file=sys.stderr)
        return 1
    counts = sweep_merge.merge(parts, n_rows, args.output_dir, why)
    shutil.rmtree(parts_dir)
    print('dask_sweep: %d tasks of up to %d rows' % (len(ranges), args.rows_per_task), file=sys.stderr)
    return sweep_merge.report('dask_sweep', n_rows, counts, args.output_dir)


def main(argv=None):
    """Command line: a local cluster of worker processes, or a running scheduler."""
    argv = sys.argv[1:] if argv is None else argv
    fmurun_args = []
    if '--' in argv:
        at = argv.index('--')
        argv, fmurun_args = argv[:at], argv[at + 1:]
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--fmurun', required=True, help='the fmurun program (the same path on every worker)')
    ap.add_argument('--table', required=True, help='the sweep table')
    ap.add_argument('--fmu', required=True, help='the .fmu file (sent to the workers)')
    ap.add_argument('--output-dir', required=True, help='where run_R.csv and summary.csv go')
    where = ap.add_mutually_exclusive_group(required=True)
    where.add_argument('--local-workers', type=int, help='start a LocalCluster of N worker processes')
    where.add_argument('--scheduler', help='address of a running Dask scheduler (HOST:PORT)')
    ap.add_argument('--rows-per-task', type=int, default=1, help='rows per task (default 1)')
    ap.add_argument('--jobs', type=int, default=1, help='fmurun --jobs in each task (default 1)')
    ap.add_argument('--allowed-failures', type=int, default=3,
                    help='with --local-workers: how often a task may lose its worker (default 3)')
    ap.add_argument('--scratch', default=None,
                    help="the workers' folder for the parts being run (default: their temporary folder)")
    args = ap.parse_args(argv)
    if args.rows_per_task < 1 or args.jobs < 1 or (args.local_workers is not None and args.local_workers < 1):
        ap.error('--rows-per-task, --jobs and --local-workers must be at least 1')
    if not os.path.isfile(args.fmu):
        ap.error('--fmu %s: not a file (give the .fmu archive)' % args.fmu)
    args.fmurun = os.path.abspath(args.fmurun) if os.path.exists(args.fmurun) else args.fmurun
    try:
        import dask
        from dask.distributed import Client, LocalCluster
    except ImportError as e:
        print('dask_sweep: Dask is not installed (Debian: apt-get install python3-distributed): %s' % e,
              file=sys.stderr)
        return 2
    os.makedirs(args.output_dir, exist_ok=True)
    try:
        if args.scheduler:
            with Client(args.scheduler) as client:
                return sweep(client, args, fmurun_args)
        with dask.config.set({'distributed.scheduler.allowed-failures': args.allowed_failures}):
            scratch = args.scratch or tempfile.gettempdir()
            with LocalCluster(n_workers=args.local_workers, threads_per_worker=1, processes=True,
                              host='127.0.0.1', dashboard_address=None,
                              local_directory=os.path.join(scratch, 'dask-worker-space')) as cluster, \
                    Client(cluster) as client:
                return sweep(client, args, fmurun_args)
    except (sweep_merge.MergeError, OSError) as e:
        print('dask_sweep: %s' % e, file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
