#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Processor-in-the-loop checks (ctest label pil): the Cortex-M flight image of a cross build
tree (BUILD/bin/felis-fw.elf) under qemu-system-arm flies the Bullet plant over slcan
(`felis pil`), against the in-process loop (`felis drop`).

  pil_test.py compare  --felis BIN --build DIR --out DIR --name N (--psi0 DEG | --random I)
                       [--randomize PCT]
      The landing JSON of `felis pil --json` must equal, byte for byte, what
      `felis drop --policy P --json` prints with the same options, P being the table the image
      embeds (BUILD/bin/felis-fw.policy.txt, written by hal/cortexm/CMakeLists.txt). The
      comparison must be able to fail: `felis drop` with the other committed table must print
      something else. The pil run's candump log must read and decode with dbc/felis.dbc
      (tests/hil/check_logs.py). --random I flies case I of `felis eval --initial random:5`.
  pil_test.py lossy    --felis BIN --build DIR --out DIR --name N
      From 90 deg with 5 % of the plant's IMU and reply frames dropped (--drop-fraction), the
      pil landing must differ from the in-process one: the bit-for-bit comparison sees a
      perturbed bus. (From 180 deg it did not, at 1 % and at 5 %: the IMU samples and replies
      lost there changed no servo command, and the landing depends on nothing else; at 20 % it
      did, by 0.15 deg of roll.)
  pil_test.py watchdog --felis BIN --build DIR --out DIR --name N
      Servo 2 silenced at 0.5 s (in free fall): from the pil run's candump log, decoded with the
      DBC, the image's telemetry shows the servo-2 fault 60-71 ms (lockstep: exact firmware
      time) after that servo's last reply, commands before it were the controller's own, and
      from the fault on only safe commands (velocity 0, kp 0, kd > 0) reach both servos. The
      same check must fail for servo 1 (never silenced), with one of the controller's own
      commands copied in after the fault, and on the log cut before the safe commands;
      check_logs.py must fail on the log with one frame of a wrong length added.
Exit status 0 on success; every failure says what differed.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, '..', '..'))
DBC = os.path.join(ROOT, 'dbc', 'felis.dbc')
CHECK_LOGS = os.path.join(ROOT, 'tests', 'hil', 'check_logs.py')
POLICIES = os.path.join(ROOT, 'config', 'policies')
BUS = 'can0'  # the bus name felis pil writes in its log
sys.path.insert(0, os.path.join(ROOT, 'tests', 'hil'))
import check_logs  # noqa: E402  (the DBC reader of the HIL log check)

SERVO_TIMEOUT_MS = 60    # hal/canbus CanBoardConfig::servo_timeout_us, the image's default
TELEMETRY_EVERY_MS = 10  # CanBoardConfig::telemetry_every_ticks at 1 ms per lockstep step
SAFE_VELOCITY_RAD_S = 0.004  # v_des 0 within half an LSB of the 12-bit +-16 rad/s field


def fail(msg):
    print(f'PIL FAIL: {msg}')
    sys.exit(1)


def run(cmd, what):
    print('$ ' + ' '.join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    sys.stdout.write(p.stderr)
    return p


def image_and_policy(build):
    image = os.path.join(build, 'bin', 'felis-fw.elf')
    note = os.path.join(build, 'bin', 'felis-fw.policy.txt')
    if not os.path.isfile(image):
        fail(f'no image {image}: the cross build did not produce it (test pil.images builds '
             f'it; by hand: cmake --preset cortex-m4 && cmake --build --preset cortex-m4)')
    if not os.path.isfile(note):
        fail(f'no {note}: which table the image embeds is unknown')
    policy = open(note).read().strip()
    if not os.path.isfile(policy):
        fail(f'{note} names {policy}, which does not exist')
    return image, policy


def other_table(policy):
    """A committed table that is not the one the image embeds (by content)."""
    mine = open(policy, 'rb').read()
    for name in ('paper.qtab', 'extended.qtab'):
        path = os.path.join(POLICIES, name)
        if open(path, 'rb').read() != mine:
            return path
    fail('no committed table differs from the embedded one')


def random_case(felis, policy, index):
    """(psi0, theta0) of case `index` of felis eval --initial random:5 --seed 7."""
    p = run([felis, 'eval', '--policy', policy, '--initial', 'random:5', '--seed', '7',
             '--json', '--threads', '1'], 'eval')
    if p.returncode != 0:
        fail(f'felis eval exit {p.returncode}')
    case = json.loads(p.stdout)['cases'][index]
    # repr() is the shortest string that reads back as the same double.
    return repr(case['psi0_deg']), repr(case['theta0_deg'])


def check_log(log):
    p = run(['/usr/bin/python3', CHECK_LOGS, '--dbc', DBC, '--log', log, '--iface', BUS],
            'check_logs')
    sys.stdout.write(p.stdout)
    return p.returncode == 0


def pil(felis, image, args, log):
    p = run([felis, 'pil', '--image', image, '--json', '--log', log] + args, 'pil')
    figures = re.search(r'pil: (\d+) lockstep steps in ([\d.]+) s wall.*?([\d.]+) frames/s',
                        p.stderr)
    if figures:
        print(f'PIL_FIGURES steps={figures.group(1)} wall_s={figures.group(2)} '
              f'frames_per_s={figures.group(3)}')
    return p


def cmd_compare(a):
    image, policy = image_and_policy(a.build)
    os.makedirs(a.out, exist_ok=True)
    if a.random is not None:
        psi0, theta0 = random_case(a.felis, policy, a.random)
        seed = str(100 + a.random)
    else:
        psi0, theta0, seed = str(a.psi0), '0', '1'
    # --opt=value: a negative angle must not read as an option.
    args = [f'--psi0={psi0}', f'--theta0={theta0}', f'--seed={seed}']
    if a.randomize:
        args += [f'--randomize={a.randomize}']
    drop = run([a.felis, 'drop', '--policy', policy, '--json'] + args, 'drop')
    log = os.path.join(a.out, a.name + '.log')
    got = pil(a.felis, image, args, log)
    print(f'IN-PROCESS {drop.stdout.strip()}\nPIL        {got.stdout.strip()}')
    if drop.returncode not in (0, 2) or '"landed"' not in drop.stdout:
        fail(f'felis drop exit {drop.returncode}')
    if got.returncode != drop.returncode:
        fail(f'felis pil exit {got.returncode}, felis drop exit {drop.returncode}')
    if got.stdout != drop.stdout:
        fail(f'the PIL landing of {image} differs from felis drop --policy {policy}')
    other = other_table(policy)
    alt = run([a.felis, 'drop', '--policy', other, '--json'] + args, 'drop')
    if alt.stdout == got.stdout:
        fail(f'the comparison cannot tell {policy} from {other}: both land the same')
    print(f'(felis drop --policy {os.path.basename(other)} lands otherwise: the comparison can '
          f'fail)')
    if not check_log(log):
        fail(f'{log} does not read or decode with {DBC}')
    print(f'PIL PASS {a.name}: equal bit for bit to felis drop --policy '
          f'{os.path.relpath(policy, ROOT)}')


def cmd_lossy(a):
    image, policy = image_and_policy(a.build)
    os.makedirs(a.out, exist_ok=True)
    drop = run([a.felis, 'drop', '--policy', policy, '--json', '--psi0=90'], 'drop')
    log = os.path.join(a.out, a.name + '.log')
    got = pil(a.felis, image, ['--psi0=90', '--drop-fraction=0.05'], log)
    print(f'IN-PROCESS {drop.stdout.strip()}\nPIL LOSSY  {got.stdout.strip()}')
    if got.returncode not in (0, 2) or '"landed"' not in got.stdout:
        fail(f'felis pil --drop-fraction 0.05 exit {got.returncode}')
    if got.stdout == drop.stdout:
        fail('5 % of the frames dropped and the landing is still the in-process one')
    print(f'PIL PASS {a.name}: a lossy bus lands otherwise, the comparison sees it')


def frames_of(log):
    """[(id, data bytes)] of a candump -L log, in order."""
    out = []
    for line in open(log):
        m = re.match(r'\(\d+\.\d+\) \S+ ([0-9A-Fa-f]{3})#([0-9A-Fa-f]*)$', line.strip())
        if m:
            out.append((int(m.group(1), 16), bytes.fromhex(m.group(2))))
    return out


def watchdog_verdict(frames, servo):
    """None if the log shows servo `servo`'s watchdog trip as the image must, else why not."""
    dbc = check_logs.parse_dbc(DBC)
    step, last_reply_ms, fault_ms = -1, None, None
    own, safe, unsafe_after = 0, {1: 0, 2: 0}, 0
    for fid, data in frames:
        msg = dbc.get(fid)
        if msg is None or len(data) != msg['dlc']:
            return f'frame {fid:03X}#{data.hex()} is not in the DBC as such'
        sig = check_logs.decode(msg, data)
        if msg['name'] == 'LockstepSync':
            step = int(sig['step'])
        elif msg['name'] == 'MitReply' and int(sig['node_id']) == servo:
            last_reply_ms = step + 1  # sent before SYNC(step + 1): sampled at that step
        elif msg['name'] == 'TelemetryStatus':
            if fault_ms is None and sig[f'fault_servo{servo}_stale'] == 1:
                fault_ms = round(sig['time'] * 1000)
        elif msg['name'].startswith('MitCommandServo'):
            if fault_ms is None:
                own += 1
            elif (abs(sig['velocity']) <= SAFE_VELOCITY_RAD_S and sig['kp'] == 0 and
                  sig['kd'] > 0):
                safe[fid] += 1
            else:
                unsafe_after += 1
    if fault_ms is None:
        return f'no telemetry shows a servo {servo} fault'
    if last_reply_ms is None:
        return f'no reply of servo {servo} before the fault'
    after = fault_ms - last_reply_ms
    print(f'servo {servo}: last reply at {last_reply_ms} ms, fault in telemetry at {fault_ms} ms '
          f'({after} ms later, watchdog {SERVO_TIMEOUT_MS} ms); {own} commands before, then '
          f'{safe[1]} + {safe[2]} safe, {unsafe_after} others')
    if not SERVO_TIMEOUT_MS <= after <= SERVO_TIMEOUT_MS + 1 + TELEMETRY_EVERY_MS:
        return f'fault {after} ms after the last reply'
    if own == 0:
        return 'no command of the controller before the fault'
    if safe[1] < 2 or safe[2] < 2 or unsafe_after != 0:
        return f'after the fault {safe[1]}/{safe[2]} safe commands and {unsafe_after} others'
    return None


def cmd_watchdog(a):
    image, _ = image_and_policy(a.build)
    os.makedirs(a.out, exist_ok=True)
    log = os.path.join(a.out, a.name + '.log')
    got = pil(a.felis, image, ['--silence-servo', '2', '--silence-at-s', '0.5', '--max-time-s',
                               '0.8'], log)
    print(f'PIL SILENCED {got.stdout.strip()}')
    if got.returncode != 0:
        fail(f'felis pil --silence-servo 2 exit {got.returncode}')
    frames = frames_of(log)
    why = watchdog_verdict(frames, 2)
    if why is not None:
        fail(f'servo 2 silenced at 0.5 s: {why}')
    # The check must be able to fail: on the timing (servo 1's bit only follows the
    # firmware's own stale flag, long after its last reply), on a command that slips through
    # after the fault, and on a log that ends before the safe commands.
    if watchdog_verdict(frames, 1) is None:
        fail('the watchdog check passes for servo 1, which was never silenced')
    first_fault = next(i for i, (fid, data) in enumerate(frames)
                       if fid == 0x100 and data[3] & 0x04)
    dbc = check_logs.parse_dbc(DBC)
    own = next(f for f in reversed(frames[:first_fault]) if f[0] == 2 and abs(
        check_logs.decode(dbc[2], f[1])['velocity']) > SAFE_VELOCITY_RAD_S)
    slipped = frames[:first_fault + 1] + [own] + frames[first_fault + 1:]
    if watchdog_verdict(slipped, 2) is None:
        fail('the watchdog check passes with a controller command after the fault')
    if watchdog_verdict(frames[:first_fault + 1], 2) is None:
        fail('the watchdog check passes on the log cut before the safe commands')
    if not check_log(log):
        fail(f'{log} does not read or decode with {DBC}')
    bad = os.path.join(a.out, a.name + '_bad_dlc.log')
    shutil.copyfile(log, bad)
    with open(bad, 'a') as f:
        f.write(f'(1.000000) {BUS} 7F0#0102\n')  # SYNC with 2 bytes: not in the DBC as such
    if check_log(bad):
        fail(f'check_logs.py accepts {bad}, whose last frame has the wrong length')
    print(f'PIL PASS {a.name}: the image\'s servo watchdog trips and only safe commands follow')


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('mode', choices=('compare', 'lossy', 'watchdog'))
    ap.add_argument('--felis', required=True)
    ap.add_argument('--build', required=True, help='cross build tree with bin/felis-fw.elf')
    ap.add_argument('--out', required=True)
    ap.add_argument('--name', required=True)
    ap.add_argument('--psi0', type=float)
    ap.add_argument('--random', type=int, help='case of felis eval --initial random:5 --seed 7')
    ap.add_argument('--randomize', type=float, default=0)
    a = ap.parse_args()
    if a.mode == 'compare' and (a.psi0 is None) == (a.random is None):
        ap.error('compare needs --psi0 or --random')
    {'compare': cmd_compare, 'lossy': cmd_lossy, 'watchdog': cmd_watchdog}[a.mode](a)


if __name__ == '__main__':
    main()
