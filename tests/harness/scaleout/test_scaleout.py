#!/usr/bin/env python3
"""test_scaleout.py CASE FMURUN FMU WORKDIR: one harness.scaleout.* ctest case.

Runs a scale-out recipe of this folder with the command lines the README shows, and
compares DIR/run_R.csv and DIR/summary.csv byte for byte with a single-machine
`fmurun --sweep` of the same table on REMUS 100 (--no-timing in both):
  dask_parts          dask_sweep.py, a LocalCluster of 2 worker processes, 3 tasks of 2 rows;
  dask_scheduler      the same on a running cluster: dask-scheduler and dask-worker
                      --nworkers 2 on 127.0.0.1, dask_sweep.py --scheduler; then parts that
                      fmurun refuses (a bad --set): reported with fmurun's message, exit 1;
  dask_killed_worker  one task per row; the worker running rows 3-3 is killed (SIGKILL)
                      after fmurun has written that row: Dask runs the task again elsewhere,
                      and the merged files still equal the single sweep (no row lost or
                      counted twice; the dead worker's copy of row 3 is left in its scratch);
  dask_lost_part      the same kill with --allowed-failures 0: the killed part's rows are
                      reported "not run" (KilledWorker), exit 1, every other row equals the
                      single sweep;
  slurm_script        slurm_sweep.sbatch run as each array task would run it (the SLURM_*
                      variables set by hand, no daemons), then sweep_merge.py; also a too
                      short array, a lost part (its rows reported not run) and overlapping
                      parts (refused, nothing written);
  slurm_cluster       the same job submitted with sbatch --wait to a single-node Slurm that
                      the test starts (slurmctld + slurmd, a private configuration on
                      127.0.0.1, auth/none) and stops, then sweep_merge.py.
Exit 77 (ctest: skipped) with the reason when Dask, Slurm or root (for slurmd) is missing.
"""
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TABLE = ('trim_speed,delta_r [deg],z0\n'
         '1.3,5,10\n1.54,-5,10\n2.0,10,20\n1.4,2,5\n1.6,-3,8\n1.8,4,15\n')
# README's Batch runs example
FMURUN_OPTIONS = ['--stop', '120', '--step', '0.05', '--output-vars', 'x,y,z,psi,u', '--no-timing']
KILLED_ROWS = '3-3'
failures = []
SKIP = 77


def check(cond, what):
    """Records a failed check (the test goes on, to report every difference)."""
    if not cond:
        failures.append(what)
        print('CHECK failed: %s' % what, file=sys.stderr)


def fake_fmurun(work, real):
    """A stand-in for fmurun: on the part KILLED_ROWS, the first time only, it runs fmurun
    and then kills its parent, the Dask worker process running the task."""
    path = os.path.join(work, 'fmurun_killing_worker')
    with open(path, 'w') as f:
        f.write('#!/bin/sh\n'
                'case " $* " in *" --rows %s "*)\n'
                '  if mkdir "%s/killed" 2>/dev/null; then\n'
                '    "%s" "$@"\n'
                '    echo $PPID > "%s/killed/pid"\n'
                '    kill -KILL $PPID\n'
                '    exit 1\n'
                '  fi;;\n'
                'esac\n'
                'exec "%s" "$@"\n' % (KILLED_ROWS, work, real, work, real))
    os.chmod(path, 0o755)
    return path


def files_of(d):
    """{name: bytes} of the files in folder d."""
    out = {}
    for name in sorted(os.listdir(d)):
        with open(os.path.join(d, name), 'rb') as f:
            out[name] = f.read()
    return out


def summary_lines(data):
    """{row: line} of a summary's bytes (no field of these runs holds a line end)."""
    lines = data.decode().splitlines()[1:]
    rows = [int(ln.split(',', 1)[0]) for ln in lines]
    check(len(rows) == len(set(rows)), 'a row is in the summary twice: %s' % rows)
    return dict(zip(rows, lines))


def run(cmd, timeout=240, env=None):
    """Runs cmd, echoing it and its output; returns (exit status, output text)."""
    print('$ ' + ' '.join(cmd), file=sys.stderr)
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       timeout=timeout, env=env, check=False)
    text = p.stdout.decode(errors='replace')
    sys.stderr.write(text)
    return p.returncode, text


def start(cmd, log_path, env=None):
    """cmd in the background, output to log_path; it ends with this test even if the test
    is killed (setpriv: parent-death signal)."""
    setpriv = shutil.which('setpriv')
    with open(log_path, 'wb') as out:
        return subprocess.Popen(([setpriv, '--pdeathsig', 'TERM', '--'] if setpriv else []) + cmd, env=env,
                                stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT)


def stop(procs):
    """Ends the processes start() began, the last first."""
    for p in reversed(procs):
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def free_ports(n):
    """n TCP ports of 127.0.0.1 free at this moment."""
    socks = [socket.socket() for _ in range(n)]
    for s in socks:
        s.bind(('127.0.0.1', 0))
    ports = [s.getsockname()[1] for s in socks]
    for s in socks:
        s.close()
    return ports


def compare(runs, ref, n_rows, lost=frozenset()):
    """runs/ against the single sweep ref/: every file the same bytes, one summary line per
    row, except the rows in lost, which must be reported not run and have no run file."""
    want, got = files_of(ref), files_of(runs) if os.path.isdir(runs) else {}
    want_summary, got_summary = want.pop('summary.csv'), got.pop('summary.csv', b'')
    want_rows, got_rows = summary_lines(want_summary), summary_lines(got_summary)
    check(sorted(got_rows) == list(range(1, n_rows + 1)), 'summary rows %s' % sorted(got_rows))
    for r in lost:
        check(',not run,' in got_rows.get(r, ''), 'row %d is not reported not run: %s' % (r, got_rows.get(r)))
        check('run_%d.csv' % r not in got, 'row %d: reported not run, but run_%d.csv was written' % (r, r))
        want.pop('run_%d.csv' % r, None)
    if not lost:
        check(got_summary == want_summary, "summary.csv differs from the single sweep's")
    for r in set(want_rows) - set(lost):
        check(got_rows.get(r) == want_rows[r], 'summary line of row %d differs' % r)
    check(sorted(got) == sorted(want), 'run files %s, expected %s' % (sorted(got), sorted(want)))
    for name in want:
        check(got.get(name) == want[name], "%s differs from the single sweep's" % name)
    return got_rows


def dask_case(case, fmurun, fmu, work, table, n_rows, ref):
    """The dask_* cases."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        print('SKIP: Dask is not installed for %s (Debian: apt-get install python3-distributed)' % sys.executable)
        return SKIP
    runs, scratch = os.path.join(work, 'runs'), os.path.join(work, 'scratch')
    killing = case in ('dask_killed_worker', 'dask_lost_part')
    per_task = '1' if killing else '2'
    program = fake_fmurun(work, fmurun) if killing else fmurun
    cmd = [sys.executable, os.path.join(HERE, 'dask_sweep.py'), '--fmurun', program, '--table', table,
           '--fmu', fmu, '--output-dir', runs]
    daemons = []
    try:
        if case == 'dask_scheduler':
            # a cluster as on many machines: a scheduler, and workers that connect to it
            port = free_ports(1)[0]
            search = os.path.dirname(os.path.realpath(sys.executable)) + ':/usr/bin'
            scheduler, worker = shutil.which('dask-scheduler', path=search), shutil.which('dask-worker', path=search)
            if not scheduler or not worker:
                print('SKIP: dask-scheduler or dask-worker not found beside %s' % sys.executable)
                return SKIP
            daemons.append(start([sys.executable, scheduler, '--host', '127.0.0.1', '--port', str(port),
                                  '--no-dashboard'], os.path.join(work, 'scheduler.out')))
            daemons.append(start([sys.executable, worker, '127.0.0.1:%d' % port, '--nworkers', '2', '--nthreads', '1',
                                  '--host', '127.0.0.1', '--no-dashboard',
                                  '--local-directory', os.path.join(work, 'workers')],
                                 os.path.join(work, 'workers.out')))
            cmd += ['--scheduler', '127.0.0.1:%d' % port, '--rows-per-task', per_task]
        else:
            cmd += ['--local-workers', '2', '--rows-per-task', per_task, '--scratch', scratch]
        if case == 'dask_lost_part':
            cmd += ['--allowed-failures', '0']
        code, _ = run(cmd + ['--'] + FMURUN_OPTIONS)
        if case == 'dask_scheduler':
            # parts that fmurun refuses (exit 2) are not retried: reported, with fmurun's message
            bad = [a if a != runs else os.path.join(work, 'refused') for a in cmd]
            bad_code, text = run(bad + ['--'] + FMURUN_OPTIONS + ['--set', 'nosuch=1'])
            check(bad_code == 1 and text.count("fmurun exited with 2: fmurun: --set: the model has no variable "
                                               "'nosuch'") == 3 and 'no part completed' in text,
                  'refused parts: exit %d, expected 1 with the 3 parts reported' % bad_code)
            check(not os.path.exists(os.path.join(work, 'refused', '.parts')), 'refused parts left .parts behind')
    finally:
        stop(daemons)
    want_code = 1 if case == 'dask_lost_part' else 0
    check(code == want_code, 'dask_sweep exit %d, expected %d' % (code, want_code))
    lost = set()
    if case == 'dask_lost_part':
        # the killed task, and any task queued on the same worker, lose their worker once
        summary = os.path.join(runs, 'summary.csv')
        if os.path.exists(summary):
            with open(summary) as f:
                lost = {int(ln.split(',', 1)[0]) for ln in f.read().splitlines()[1:] if ',not run,' in ln}
        check(3 in lost and len(lost) < n_rows, 'rows reported not run: %s (expected 3, not all)' % sorted(lost))
    rows = compare(runs, ref, n_rows, lost)
    for r in lost:
        check('KilledWorker' in rows.get(r, ''), 'row %d: not run without the reason: %s' % (r, rows.get(r)))
    if killing:
        pid_file = os.path.join(work, 'killed', 'pid')
        check(os.path.exists(pid_file), 'no worker was killed')
        if os.path.exists(pid_file):
            with open(pid_file) as f:
                pid = int(f.read())
            alive = True
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                alive = False
            check(not alive, 'the killed worker %d is still alive' % pid)
        left = [d for d in os.listdir(scratch) if d.startswith('sweep_rows_%s_' % KILLED_ROWS)]
        check(len(left) == 1 and os.path.exists(os.path.join(scratch, left[0], 'out', 'run_3.csv')),
              'the killed attempt left %s in %s' % (left, scratch))
    return 0


def merge_cmd(table, out, parts_dir):
    """The merge step as the README gives it (the shell expands PARTS_DIR/*)."""
    parts = sorted(os.path.join(parts_dir, d) for d in os.listdir(parts_dir)) if os.path.isdir(parts_dir) else []
    return [sys.executable, os.path.join(HERE, 'sweep_merge.py'), '--table', table, '--output-dir', out] + parts


def job_args(table, parts_dir, fmurun, fmu):
    """The arguments of slurm_sweep.sbatch: 2 rows per task."""
    return ['2', table, parts_dir, fmurun] + FMURUN_OPTIONS + [fmu]


def run_tasks(script_args, tasks, count):
    """Runs the job script as Slurm runs array tasks 1..tasks of an array of count."""
    codes = []
    for k in range(1, tasks + 1):
        env = dict(os.environ, SLURM_ARRAY_TASK_ID=str(k), SLURM_ARRAY_TASK_COUNT=str(count),
                   SLURM_CPUS_PER_TASK='1')
        codes.append(run(['bash', os.path.join(HERE, 'slurm_sweep.sbatch')] + script_args, env=env))
    return codes


def slurm_script_case(fmurun, fmu, work, table, n_rows, ref):
    """slurm_script: the job script and the merge step without the daemons."""
    parts, runs = os.path.join(work, 'parts'), os.path.join(work, 'runs')
    codes = run_tasks(job_args(table, parts, fmurun, fmu), 3, 3)
    check(all(c == 0 for c, _ in codes), 'array tasks exit %s' % [c for c, _ in codes])
    check(sorted(os.listdir(parts)) == ['rows_1-2', 'rows_3-4', 'rows_5-6'], 'parts %s' % os.listdir(parts))
    pristine = os.path.join(work, 'pristine_parts')  # the merge moves the run files out of the parts
    shutil.copytree(parts, pristine)
    code, _ = run(merge_cmd(table, runs, parts))
    check(code == 0, 'merge exit %d' % code)
    compare(runs, ref, n_rows)
    # an array of 2 tasks cannot cover 6 rows at 2 per task: every task refuses
    short = os.path.join(work, 'short')
    codes = run_tasks(job_args(table, short, fmurun, fmu), 2, 2)
    check(all(c == 2 and 'submit with --array=1-3' in t for c, t in codes), 'a short array was not refused')
    check(not os.path.exists(short), 'a short array wrote %s' % short)
    # a part that never ran: its rows are reported, the others merged
    lost_parts, lost_runs = os.path.join(work, 'lost_parts'), os.path.join(work, 'lost_runs')
    shutil.copytree(pristine, lost_parts)
    shutil.rmtree(os.path.join(lost_parts, 'rows_3-4'))
    code, _ = run(merge_cmd(table, lost_runs, lost_parts))
    check(code == 1, 'merge with a lost part: exit %d, expected 1' % code)
    rows = compare(lost_runs, ref, n_rows, {3, 4})
    check('no part reported this row' in rows.get(3, ''), 'row 3: %s' % rows.get(3))
    # overlapping parts count a row twice: refused before anything is written
    dup_parts, dup_runs = os.path.join(work, 'dup_parts'), os.path.join(work, 'dup_runs')
    shutil.copytree(pristine, dup_parts)
    code, _ = run([fmurun, '--sweep', table, '--rows', '2-3', '--output-dir', os.path.join(dup_parts, 'rows_2-3')] +
                  FMURUN_OPTIONS + [fmu])
    check(code == 0, 'fmurun --rows 2-3 exit %d' % code)
    code, text = run(merge_cmd(table, dup_runs, dup_parts))
    check(code == 2 and 'row 2 is in two parts' in text, 'overlapping parts: exit %d' % code)
    check(not os.path.exists(dup_runs), 'overlapping parts were merged into %s' % dup_runs)
    return 0


SLURM_CONF = """ClusterName=fmuruntest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
# a private test cluster on 127.0.0.1 only: no munge key to manage
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation={dir}/state
SlurmdSpoolDir={dir}/spool
SlurmctldPidFile={dir}/slurmctld.pid
SlurmdPidFile={dir}/slurmd.pid
SlurmctldLogFile={dir}/slurmctld.log
SlurmdLogFile={dir}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=fmurun1 NodeHostname=localhost NodeAddr=127.0.0.1 CPUs={cpus} State=UNKNOWN
PartitionName=batch Nodes=fmurun1 Default=YES MaxTime=10 State=UP
"""


def slurm_cluster_case(fmurun, fmu, work, table, n_rows, ref):
    """slurm_cluster: sbatch on a single-node Slurm of this test's own."""
    if os.geteuid() != 0:
        print('SKIP: slurmd must run as root to start jobs (run the test as root, as CI does)')
        return SKIP
    search = os.environ.get('PATH', '') + ':/usr/sbin:/sbin'  # the daemons are in sbin
    prog = {p: shutil.which(p, path=search) for p in ('slurmctld', 'slurmd', 'sbatch', 'sinfo', 'scancel')}
    missing = [p for p, path in prog.items() if not path]
    if missing:
        print('SKIP: %s not installed (Debian: apt-get install slurm-wlm)' % ', '.join(missing))
        return SKIP
    d = os.path.join(work, 'slurm')
    for sub in ('state', 'spool'):
        os.makedirs(os.path.join(d, sub))
    ctld_port, d_port = free_ports(2)
    conf = os.path.join(d, 'slurm.conf')
    with open(conf, 'w') as f:
        f.write(SLURM_CONF.format(ctld_port=ctld_port, d_port=d_port, dir=d, cpus=os.cpu_count() or 1))
    env = dict(os.environ, SLURM_CONF=conf)
    daemons = []
    try:
        for name, cmd in (('slurmctld', ['-D', '-f', conf]), ('slurmd', ['-D', '-f', conf, '-N', 'fmurun1'])):
            daemons.append(start([prog[name]] + cmd, os.path.join(d, name + '.out'), env))
        deadline, state = time.time() + 60, ''
        while time.time() < deadline and state != 'idle':
            time.sleep(0.5)
            p = subprocess.run([prog['sinfo'], '-h', '-o', '%T'], env=env, capture_output=True, timeout=20, check=False)
            state = p.stdout.decode().strip()
        if state != 'idle':
            for name in ('slurmctld.log', 'slurmd.log', 'slurmctld.out', 'slurmd.out'):
                path = os.path.join(d, name)
                if os.path.exists(path):
                    with open(path, errors='replace') as f:
                        sys.stderr.write('--- %s\n%s' % (name, f.read()[-3000:]))
        check(state == 'idle', 'the test node is "%s" after 60 s, not idle' % state)
        if state != 'idle':
            return 0
        parts, runs = os.path.join(work, 'parts'), os.path.join(work, 'runs')
        code, _ = run([prog['sbatch'], '--wait', '--array=1-3', '--output=%s/slurm-%%A_%%a.out' % work, '--time=5',
                       os.path.join(HERE, 'slurm_sweep.sbatch')] + job_args(table, parts, fmurun, fmu),
                      timeout=300, env=env)
        check(code == 0, 'sbatch --wait exit %d' % code)
        for name in sorted(os.listdir(work)):
            if name.startswith('slurm-'):
                with open(os.path.join(work, name), errors='replace') as f:
                    sys.stderr.write('--- %s\n%s' % (name, f.read()))
        code, _ = run(merge_cmd(table, runs, parts))
        check(code == 0, 'merge exit %d' % code)
        compare(runs, ref, n_rows)
    finally:
        try:
            subprocess.run([prog['scancel'], '--full', '--quiet', '--name=fmurun-sweep'], env=env, timeout=30,
                           check=False)
        except subprocess.TimeoutExpired:
            print('scancel did not answer within 30 s', file=sys.stderr)
        stop(daemons)
    return 0


def main():
    """Sets up the table and the single-machine sweep, runs the case, reports."""
    case, fmurun, fmu, work = sys.argv[1:5]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    table = os.path.join(work, 'table.csv')
    with open(table, 'w') as f:
        f.write(TABLE)
    n_rows = TABLE.count('\n') - 1
    ref = os.path.join(work, 'single')
    code, _ = run([fmurun, '--sweep', table, '--jobs', '2', '--output-dir', ref] + FMURUN_OPTIONS + [fmu])
    check(code == 0, 'single-machine sweep exit %d' % code)
    cases = {'slurm_script': slurm_script_case, 'slurm_cluster': slurm_cluster_case}
    if case.startswith('dask_'):
        code = dask_case(case, fmurun, fmu, work, table, n_rows, ref)
    elif case in cases:
        code = cases[case](fmurun, fmu, work, table, n_rows, ref)
    else:
        print('unknown case %s' % case, file=sys.stderr)
        return 2
    if code == SKIP:
        return SKIP
    print('%s: %d failed checks' % (case, len(failures)))
    if not failures:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
