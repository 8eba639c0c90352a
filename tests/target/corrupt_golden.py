# SPDX-License-Identifier: MIT
"""Copy a golden-vector file with one output byte of one record changed and the CRC-32
re-sealed, so only the bit-for-bit comparison can notice (target.golden.detects_mismatch).

  python3 corrupt_golden.py IN.bin OUT.bin RECORD
"""
import struct
import sys
import zlib

HEADER, IN_B, OUT_B = 32, 48, 60


def main():
    src, dst, record = sys.argv[1], sys.argv[2], int(sys.argv[3])
    data = bytearray(open(src, "rb").read())
    n = struct.unpack_from("<I", data, 12)[0]
    rec_off = struct.unpack_from("<I", data, 24)[0]
    if not 0 <= record < n:
        sys.exit(f"corrupt_golden.py: record {record} out of range (0..{n - 1})")
    # Byte 20 of the output record: the lowest byte of the estimated psi.
    data[rec_off + record * (IN_B + OUT_B) + IN_B + 20] ^= 0x01
    struct.pack_into("<I", data, len(data) - 4, zlib.crc32(bytes(data[:-4])) & 0xFFFFFFFF)
    open(dst, "wb").write(bytes(data))
    return 0


if __name__ == "__main__":
    sys.exit(main())
