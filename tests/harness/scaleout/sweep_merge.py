#!/usr/bin/env python3
"""Merge step of a sweep run in parts (fmurun --sweep TABLE --rows A-B, one part per task).

    python3 sweep_merge.py --table TABLE.csv --output-dir DIR PART_DIR...

Moves every part's run_R.csv into DIR and writes DIR/summary.csv: the parts' header once,
then one line per row of the table in row order, the bytes fmurun wrote. A row that no part
reported gets a "not run" line; a row reported twice, or parts whose headers differ, stop
the merge before anything is moved. Exit status as fmurun --sweep: 0 every row completed,
1 a row failed or was not run, 2 bad usage or inconsistent parts.
Only the Python standard library is used, so the step runs wherever fmurun does.
"""
import argparse
import os
import shutil
import sys


class MergeError(Exception):
    """The parts cannot be merged into one sweep (exit 2)."""


def table_rows(path):
    """Rows of a sweep table counted as fmurun counts them: non-blank lines after the header."""
    with open(path, 'rb') as f:
        lines = f.read().split(b'\n')
    if lines and lines[0].startswith(b'\xef\xbb\xbf'):
        lines[0] = lines[0][3:]
    filled = [ln for ln in lines if ln.rstrip(b'\r').strip(b' \t')]
    if len(filled) < 2:
        raise MergeError('%s: no header and rows' % path)
    return len(filled) - 1


def split_records(data):
    """CSV records of a file's bytes, line ends kept; a quoted field may hold line ends."""
    records, start, quoted = [], 0, False
    for i, byte in enumerate(data):
        if byte == 0x22:
            quoted = not quoted
        elif byte == 0x0A and not quoted:
            records.append(data[start:i + 1])
            start = i + 1
    if start < len(data):
        records.append(data[start:] + b'\n')
    return records


def read_summary(part_dir):
    """(header, {row: line}) of a part's summary.csv."""
    path = os.path.join(part_dir, 'summary.csv')
    with open(path, 'rb') as f:
        records = split_records(f.read())
    if not records or not records[0].startswith(b'row,status,'):
        raise MergeError('%s: not a fmurun --sweep summary' % path)
    lines = {}
    for rec in records[1:]:
        field = rec.split(b',', 1)[0]
        if not field.isdigit():
            raise MergeError('%s: a line without a row number: %r' % (path, rec[:60]))
        row = int(field)
        if row in lines:
            raise MergeError('%s: row %d twice' % (path, row))
        lines[row] = rec
    return records[0], lines


def not_run_line(header, row, why):
    """A summary line for a row no part reported, shaped as fmurun writes its not-run rows."""
    columns = len(split_fields(header.rstrip(b'\r\n')))
    message = why.replace('"', '""')
    return b'%d,not run' % row + b',' * (columns - 2) + ('"%s"' % message).encode() + b'\n'


def split_fields(header):
    """The fields of a header line (names may be quoted and hold commas)."""
    fields, cur, quoted = [], b'', False
    for byte in header:
        ch = bytes([byte])
        if ch == b'"':
            quoted = not quoted
        if ch == b',' and not quoted:
            fields.append(cur)
            cur = b''
        else:
            cur += ch
    fields.append(cur)
    return fields


def merge(parts, n_rows, out_dir, why_missing=None):
    """Merges the summaries {part_dir: (header, {row: line})} of rows 1..n_rows into out_dir,
    moving each reported row's run_R.csv from its part; why_missing {row: reason} explains
    rows no part reported. Returns (ok, failed, not_run)."""
    header, owner = None, {}
    for part_dir, (head, lines) in parts.items():
        if header is None:
            header = head
        elif head != header:
            raise MergeError('%s: its summary header differs from the other parts\' (other options?)' % part_dir)
        for row in lines:
            if row < 1 or row > n_rows:
                raise MergeError('%s: row %d, but the table has rows 1-%d' % (part_dir, row, n_rows))
            if row in owner:
                raise MergeError('row %d is in two parts: %s and %s' % (row, owner[row], part_dir))
            owner[row] = part_dir
    if header is None:
        raise MergeError('no part to merge')
    os.makedirs(out_dir, exist_ok=True)
    ok = failed = not_run = 0
    out = [header]
    for row in range(1, n_rows + 1):
        if row not in owner:
            out.append(not_run_line(header, row, (why_missing or {}).get(row, 'no part reported this row')))
            not_run += 1
            continue
        line = parts[owner[row]][1][row]
        out.append(line)
        status = line.split(b',', 2)[1]
        ok += status == b'ok'
        failed += status == b'failed'
        not_run += status == b'not run'
        name = 'run_%d.csv' % row
        src = os.path.join(owner[row], name)
        if os.path.exists(src) and os.path.realpath(owner[row]) != os.path.realpath(out_dir):
            shutil.move(src, os.path.join(out_dir, name))
    tmp = os.path.join(out_dir, '.summary.csv.part')
    with open(tmp, 'wb') as f:
        f.write(b''.join(out))
    os.replace(tmp, os.path.join(out_dir, 'summary.csv'))
    return ok, failed, not_run


def report(prog, n_rows, counts, out_dir):
    """The closing line, as fmurun's; returns the exit status."""
    ok, failed, not_run = counts
    print('%s: %d runs: %d ok, %d failed, %d not run; summary: %s' %
          (prog, n_rows, ok, failed, not_run, os.path.join(out_dir, 'summary.csv')), file=sys.stderr)
    return 0 if ok == n_rows else 1


def main(argv=None):
    """Command line of the merge step."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--table', required=True, help='the sweep table all parts ran')
    ap.add_argument('--output-dir', required=True, help='where the merged files go')
    ap.add_argument('parts', nargs='+', help="the parts' --output-dir folders")
    args = ap.parse_args(argv)
    try:
        n_rows = table_rows(args.table)
        parts = {}
        for part in args.parts:
            if os.path.exists(os.path.join(part, 'summary.csv')):
                parts[part] = read_summary(part)
            else:
                print('sweep_merge: %s has no summary.csv: its rows are reported not run' % part, file=sys.stderr)
        counts = merge(parts, n_rows, args.output_dir)
    except (MergeError, OSError) as e:
        print('sweep_merge: %s' % e, file=sys.stderr)
        return 2
    return report('sweep_merge', n_rows, counts, args.output_dir)


if __name__ == '__main__':
    sys.exit(main())
