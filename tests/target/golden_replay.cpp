// SPDX-License-Identifier: MIT
// Golden-vector replay on the target: a recorded fall (tests/data/golden_*.bin, written on the
// host by felis_golden_gen, format in tests/firmware/golden_format.hpp) is streamed in over
// semihosting and every record's inputs go through fw::Controller::Step() on the Cortex-M;
// the encoded outputs must equal the host's byte for byte, and the file's CRC must check.
//
//   target_golden_replay.elf /abs/path/golden_fall_180.bin     (under qemu-run.sh)
//
// Each Step() is bracketed by the benchmark markers (tests/bench/target), so the same run
// gives exact per-tick instruction counts under the TCG plugin (target_bench.py).
#include <cstdint>
#include <cstring>

#include "bench_markers.hpp"
#include "felis/fw/controller.hpp"
#include "felis/hal/cortexm/console.hpp"
#include "felis/hal/cortexm/semihosting.hpp"
#include "golden_format.hpp"
#include "target_check.hpp"

namespace cm = felis::hal::cortexm;
namespace fw = felis::fw;
namespace golden = felis::golden;

namespace {

constexpr size_t kMaxTableBytes = 40 * 1024;  // int8 paper table: 25.7 KB
constexpr size_t kRecordBytes = golden::kInputBytes + golden::kOutputBytes;
constexpr size_t kChunkRecords = 16;

// Static storage: the table must outlive the controller; nothing large on the stack.
alignas(4) uint8_t g_table[kMaxTableBytes];
uint8_t g_chunk[kChunkRecords * kRecordBytes];
char g_cmdline[256];
fw::Controller g_controller{fw::DefaultControllerConfig()};

struct Reader {
  int handle = -1;
  uint32_t crc = 0;
  uint64_t bytes = 0;
  // Reads exactly n bytes (CRC'd) or fails.
  bool Read(uint8_t* buf, size_t n) {
    if (n == 0) return true;
    const int got = cm::semihost::Read(handle, buf, n);
    if (got != static_cast<int>(n)) return false;
    crc = fw::Crc32(buf, n, crc);
    bytes += n;
    return true;
  }
};

// The path is the first argument after the program name.
const char* PathArgument() {
  if (!cm::semihost::GetCmdline(g_cmdline, sizeof g_cmdline)) return nullptr;
  char* p = std::strchr(g_cmdline, ' ');
  if (p == nullptr) return nullptr;
  while (*p == ' ') ++p;
  char* end = std::strchr(p, ' ');
  if (end != nullptr) *end = '\0';
  return *p != '\0' ? p : nullptr;
}

// Tags the tick just measured for the instruction-count benchmark.
void TagTick(const fw::TickOutputs& out, const fw::Controller& c) {
  switch (out.telemetry.phase) {
    case fw::Phase::kHeld:
      bench_tag_held();
      break;
    case fw::Phase::kFalling:
      if ((out.telemetry.tick - c.release_tick()) % c.config().policy_period_ticks == 0) {
        bench_tag_policy();
      } else {
        bench_tag_falling();
      }
      break;
    case fw::Phase::kLanded:
      bench_tag_landed();
      break;
    case fw::Phase::kFault:
      break;
  }
}

}  // namespace

int main() {
  using golden::detail::Get16;
  using golden::detail::Get32;
  felis::target::Checker check("golden");
  felis::bench::BenchCalibrate();
  const char* path = PathArgument();
  if (!check.Expect(path != nullptr, "golden file path argument")) return check.Finish();
  Reader in;
  in.handle = cm::semihost::OpenRead(path);
  if (!check.Expect(in.handle >= 0, "golden file opens")) return check.Finish();

  uint8_t header[golden::kHeaderBytes];
  if (!check.Expect(in.Read(header, sizeof header), "header read")) return check.Finish();
  const uint32_t table_bytes = Get32(header + 8);
  const uint32_t num_records = Get32(header + 12);
  const uint32_t rec_off = Get32(header + 24);
  const bool header_ok =
      std::memcmp(header, "FGLD", 4) == 0 && Get16(header + 4) == golden::kVersion &&
      Get16(header + 6) == golden::kHeaderBytes && Get16(header + 16) == golden::kInputBytes &&
      Get16(header + 18) == golden::kOutputBytes && Get32(header + 20) == golden::kHeaderBytes &&
      rec_off == ((golden::kHeaderBytes + table_bytes + 3u) & ~3u) && table_bytes <= kMaxTableBytes;
  if (!check.Expect(header_ok, "golden header valid (and table fits)")) return check.Finish();
  uint8_t pad[4];
  if (!check.Expect(in.Read(g_table, table_bytes) &&
                        in.Read(pad, rec_off - golden::kHeaderBytes - table_bytes),
                    "table read")) {
    return check.Finish();
  }
  check.Expect(g_controller.Start(g_table, table_bytes) == fw::QTableError::kOk,
               "embedded table accepted");

  uint32_t mismatches = 0;
  int64_t first_mismatch = -1;
  uint32_t done = 0;
  bool read_ok = true;
  while (done < num_records && read_ok) {
    const uint32_t n = num_records - done < kChunkRecords ? num_records - done : kChunkRecords;
    read_ok = in.Read(g_chunk, n * kRecordBytes);
    for (uint32_t i = 0; read_ok && i < n; ++i) {
      const uint8_t* rec = g_chunk + i * kRecordBytes;
      const fw::TickInputs inputs = golden::DecodeInputs(rec);
      bench_begin();
      const fw::TickOutputs out = g_controller.Step(inputs);
      bench_end();
      TagTick(out, g_controller);
      uint8_t enc[golden::kOutputBytes];
      golden::EncodeOutputs(out, enc);
      if (std::memcmp(enc, rec + golden::kInputBytes, golden::kOutputBytes) != 0) {
        if (first_mismatch < 0) first_mismatch = done + i;
        ++mismatches;
      }
    }
    done += n;
  }
  check.Expect(read_ok, "all records read");
  const uint32_t crc_computed = in.crc;
  uint8_t trailer[4];
  check.Expect(in.Read(trailer, 4) && Get32(trailer) == crc_computed, "file CRC-32 matches");
  uint8_t extra[1];
  check.Expect(cm::semihost::Read(in.handle, extra, 1) == 0, "nothing after the CRC");
  cm::semihost::Close(in.handle);
  check.ExpectEq(mismatches, 0, "target outputs equal the host's, bit for bit");

  cm::ConsoleWrite("golden: ");
  cm::ConsoleWrite(path);
  cm::ConsoleWrite(": ");
  cm::ConsoleWriteInt(done);
  cm::ConsoleWrite(" records replayed, ");
  cm::ConsoleWriteInt(mismatches);
  cm::ConsoleWrite(" mismatches");
  if (first_mismatch >= 0) {
    cm::ConsoleWrite(" (first at record ");
    cm::ConsoleWriteInt(first_mismatch);
    cm::ConsoleWrite(")");
  }
  cm::ConsoleWrite(", release at tick ");
  cm::ConsoleWriteInt(g_controller.release_tick());
  cm::ConsoleWrite(", impact at tick ");
  cm::ConsoleWriteInt(g_controller.impact_tick());
  cm::ConsoleWrite("\n");
  return check.Finish();
}
