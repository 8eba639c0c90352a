# SPDX-License-Identifier: MIT
"""Write a deterministic synthetic policy table in the felis Q-table format (version 1,
documented in firmware/include/felis/fw/qtable.hpp), written from that documentation alone.

  python3 gen_synthetic_policy.py OUT.fqtb

Only a fallback so the firmware image builds and self-tests before a committed policy file
exists (FELIS_DEFAULT_POLICY in hal/cortexm/CMakeLists.txt prefers a committed one). The
paper's state space (psi x theta, 32 x 32 bins over [-180, 180) deg, wrapping), 5 levels per
servo at -90/-45/0/45/90 deg, int8 values from a fixed hash (ties, if any, go to the lowest
action by the format's rule), scale 1.0. Being an independent writer it also cross-checks the
firmware's parser on the target.
"""
import struct
import sys
import zlib

FEATURE_PSI, FEATURE_THETA = 1, 2
VALUE_INT8 = 1
SERVOS, LEVELS, BINS = 2, 5, 32
LEVELS_DEG = (-90, -45, 0, 45, 90)


def ba(deg):
    """Binary angle (2^32 per turn) as int32, exact for multiples of 45 deg."""
    raw = (deg * (1 << 32) // 360) & 0xFFFFFFFF
    return raw - (1 << 32) if raw >= 1 << 31 else raw


def main():
    out = sys.argv[1]
    dims = ((FEATURE_PSI, BINS), (FEATURE_THETA, BINS))
    states = BINS * BINS
    actions = LEVELS ** SERVOS
    header_bytes = 24 + 12 * len(dims) + 4 * SERVOS * LEVELS
    blob = bytearray(b"FQTB")
    blob += struct.pack("<HHBBBBIHHi", 1, header_bytes, len(dims), VALUE_INT8, SERVOS, LEVELS,
                        states, actions, 0, 1 << 16)
    for feature, bins in dims:
        blob += struct.pack("<BBHiI", feature, 1, bins, -(1 << 31), (1 << 32) // bins)
    for _servo in range(SERVOS):
        for deg in LEVELS_DEG:
            blob += struct.pack("<i", ba(deg))
    assert len(blob) == header_bytes
    for s in range(states):
        for a in range(actions):
            h = ((s * 7919 + a * 104729 + 12345) * 2654435761) & 0xFFFFFFFF
            blob += struct.pack("<b", (h >> 24) - 128)
    blob += struct.pack("<I", zlib.crc32(bytes(blob)) & 0xFFFFFFFF)
    with open(out, "wb") as f:
        f.write(blob)
    return 0


if __name__ == "__main__":
    sys.exit(main())
