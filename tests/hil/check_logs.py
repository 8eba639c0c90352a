#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Checks one candump -L log from a felis run.

1. python-can's LogReader (Debian's python3-can, /usr/bin/python3) reads every line;
2. can-utils' log2asc converts it, with one ASC line per frame;
3. every frame's ID and DLC are defined in the DBC, decoded with the DBC's own factor/offset
   and bit layout (a small independent DBC reader here, not the C++ codec);
4. where Debian's python3-canmatrix is installed, canmatrix's own DBC reader decodes every
   frame to the same raw signal values (a second, third-party reading of the DBC);
5. if LOG's sibling LOG_commands.csv exists (what the controller asked for, in micro-SI), the
   servo command frames in the log decode with the DBC's scaling to those commands, in order,
   within half an LSB.
Usage: check_logs.py --dbc felis.dbc --log run.log [--iface NAME (default: the log's own)]
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import tempfile
import warnings

import can

try:
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        import canmatrix
        import canmatrix.formats
except ImportError:
    canmatrix = None


def parse_dbc(path):
    msgs, cur = {}, None
    bo = re.compile(r'^BO_ (\d+) (\w+): (\d+) (\w+)')
    sg = re.compile(r'^ SG_ (\w+) : (\d+)\|(\d+)@([01])([+-]) \(([^,]+),([^)]+)\) '
                    r'\[([^|]+)\|([^\]]+)\]')
    for line in open(path):
        m = bo.match(line)
        if m:
            cur = {'name': m.group(2), 'dlc': int(m.group(3)), 'signals': {}}
            msgs[int(m.group(1))] = cur
            continue
        m = sg.match(line)
        if m and cur is not None:
            cur['signals'][m.group(1)] = dict(
                start=int(m.group(2)), length=int(m.group(3)), intel=m.group(4) == '1',
                signed=m.group(5) == '-', factor=float(m.group(6)), offset=float(m.group(7)),
                min=float(m.group(8)), max=float(m.group(9)))
    return msgs


def raw_value(data, s):
    if s['intel']:
        v = int.from_bytes(bytes(data), 'little') >> s['start'] & ((1 << s['length']) - 1)
    else:  # Motorola: start = MSB in DBC numbering; walk down through the bytes
        v, bit = 0, s['start']
        for _ in range(s['length']):
            v = (v << 1) | ((data[bit // 8] >> (bit % 8)) & 1)
            bit = bit - 1 if bit % 8 else bit + 15
    if s['signed'] and v >> (s['length'] - 1):
        v -= 1 << s['length']
    return v


def decode(msg, data):
    return {n: raw_value(data, s) * s['factor'] + s['offset'] for n, s in msg['signals'].items()}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--dbc', required=True)
    ap.add_argument('--log', required=True)
    ap.add_argument('--iface', help="bus name for log2asc (default: the log's first frame's)")
    a = ap.parse_args()
    dbc = parse_dbc(a.dbc)
    frames = list(can.LogReader(a.log))
    lines = sum(1 for ln in open(a.log) if ln.strip())
    if not frames or len(frames) != lines:
        sys.exit(f'FAIL python-can LogReader read {len(frames)} of {lines} lines of {a.log}')
    iface = a.iface or frames[0].channel
    with tempfile.NamedTemporaryFile(suffix='.asc') as asc:
        subprocess.run(['log2asc', '-I', a.log, '-O', asc.name, iface], check=True)
        asc_frames = [ln for ln in open(asc.name) if re.match(r'^\s*\d+\.\d+\s+\d+\s+[0-9A-Fa-f]+x?\s+Rx', ln)]
    if len(asc_frames) != len(frames):
        sys.exit(f'FAIL log2asc wrote {len(asc_frames)} frames for {len(frames)}')
    cm_db = None
    if canmatrix is not None:
        import logging
        logging.disable(logging.WARNING)  # canmatrix lists the formats it lacks
        cm_db = canmatrix.formats.loadp_flat(a.dbc)
    cm_checked = 0
    servo_cmds = []
    for f in frames:
        if f.is_error_frame:
            continue
        msg = dbc.get(f.arbitration_id)
        if msg is None or f.dlc != msg['dlc']:
            sys.exit(f'FAIL frame {f.arbitration_id:03X} dlc {f.dlc} not in the DBC as such')
        sig = decode(msg, f.data)
        if cm_db is not None:
            cm = cm_db.frame_by_id(canmatrix.ArbitrationId(f.arbitration_id)).decode(bytearray(f.data))
            for n, s in msg['signals'].items():
                if cm[n].raw_value != raw_value(f.data, s):
                    sys.exit(f'FAIL {msg["name"]}.{n}: canmatrix raw {cm[n].raw_value}, '
                             f'ours {raw_value(f.data, s)}')
            cm_checked += 1
        for n, v in sig.items():
            s = msg['signals'][n]
            if not s['min'] - abs(s['factor']) <= v <= s['max'] + abs(s['factor']):
                sys.exit(f'FAIL {msg["name"]}.{n} = {v} outside [{s["min"]}, {s["max"]}]')
        if f.arbitration_id in (1, 2) and bytes(f.data[:7]) != b'\xff' * 7:
            servo_cmds.append((f.arbitration_id, sig, msg))
    checked = 0
    csv_path = os.path.splitext(a.log)[0] + '_commands.csv'
    if os.path.exists(csv_path):
        rows = list(csv.DictReader(open(csv_path)))
        # A controller-written CSV (with the 'safe' column) lists every command it sent; the
        # test-written one stops at the fault, when the backend takes over.
        exact = rows and 'safe' in rows[0]
        if len(servo_cmds) < len(rows) or (exact and len(servo_cmds) != len(rows)):
            sys.exit(f'FAIL {len(rows)} commands logged by the controller, {len(servo_cmds)} on the bus')
        for row, (node, sig, msg) in zip(rows, servo_cmds):
            if int(row['servo']) != node:
                sys.exit(f'FAIL command order: servo {row["servo"]} logged, {node} on the bus')
            for col, name in (('position_urad', 'position'), ('velocity_urad_s', 'velocity'),
                              ('kd_unm_s_per_rad', 'kd')):
                want = int(row[col]) * 1e-6
                s = msg['signals'][name]
                lo, hi = s['offset'], s['offset'] + s['factor'] * ((1 << s['length']) - 1)
                want = min(max(want, lo), hi)
                if abs(sig[name] - want) > s['factor'] / 2 + 1e-9:
                    sys.exit(f'FAIL servo {node} {name}: DBC decode {sig[name]} vs logged {want}')
            checked += 1
    cm_note = (f'{cm_checked} decoded identically by canmatrix' if cm_db is not None
               else 'canmatrix not installed (python3-canmatrix): no third-party DBC cross-check')
    print(f'log {os.path.basename(a.log)}: {len(frames)} frames read by python-can and log2asc, '
          f'all in the DBC, {cm_note}; {checked} servo commands match the controller log')


if __name__ == '__main__':
    main()
