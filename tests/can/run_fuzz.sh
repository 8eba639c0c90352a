#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs the codec fuzzer for a bounded time from a seed corpus of valid frames (so the fuzzer
# starts inside every decoder, not only in the "unknown ID" branch). Usage: BIN SECONDS DIR
set -euo pipefail
bin=$1 seconds=$2 dir=$3
mkdir -p "$dir"
seed() { printf "$2" > "$dir/seed_$1"; }
# id lo, id hi, dlc, data...
seed mit_cmd   '\x01\x00\x08\x80\x00\x80\x00\x00\x00\x08\x00'
seed mit_spec  '\x02\x00\x08\xff\xff\xff\xff\xff\xff\xff\xfc'
seed mit_reply '\x00\x00\x06\x02\x80\x00\x00\x0f\xff'
seed gyro      '\x20\x00\x08\x34\x12\xff\xff\x02\x01\x01\x80'
seed status    '\x00\x01\x08\xef\xbe\x03\x05\x04\x03\x02\x01'
seed attitude  '\x01\x01\x08\x00\x80\x00\x40\xff\x03\x18\x00'
seed sync      '\xf0\x07\x05\x03\x02\x01\x00\x04'
seed control   '\xf2\x07\x08\x02\x01\x01\x00\x2a\x00\x00\x00'
# The same inputs are read as an slcan stream too (codec_fuzz.cpp): a few lines to start from.
seed slcan     't0218E803000000000000\rt0006018000000FFF\r'
seed slcan_bad 'S8\rO\rt8001AA\rt0019\r\x07T1234567800\r'
# -rss_limit_mb keeps a runaway input from starving the shared 2-core machine.
exec "$bin" -max_total_time="$seconds" -max_len=64 -rss_limit_mb=1024 -print_final_stats=1 "$dir"
