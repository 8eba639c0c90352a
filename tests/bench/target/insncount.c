/* SPDX-License-Identifier: MIT */
/* Exact guest instruction counts per controller tick, as a QEMU TCG plugin (API v1; Debian's
 * qemu 7.2 loads plugins but ships no qemu-plugin.h, so the few prototypes used are declared
 * here, matching include/qemu/qemu-plugin.h of QEMU 7.2).
 *
 * The guest brackets each measured region with calls to marker functions (empty, noinline):
 *   bench_begin();  <region>;  bench_end();  bench_tag_<kind>();
 * An instruction counter runs inline on every executed instruction; at the entry of
 * bench_begin/bench_end the plugin snapshots it, and bench_tag_<kind> adds the last region
 * to <kind>'s statistics. The constant overhead of the markers themselves (the begin marker's
 * return, the call of the end marker) is measured by an empty region tagged "calib", which
 * the report subtracts. Kinds are given as plugin arguments:
 *   -plugin libfelis_insncount.so,tag=held,tag=falling,tag=policy,tag=calib
 * At exit one line per kind goes to the plugin log (qemu -d plugin, stderr):
 *   insncount: kind=held n=300 sum=123456 min=400 max=420
 * With profile=N it also attributes the instructions executed inside regions to the function
 * (ELF symbol) they belong to and prints the N largest:
 *   insncount: profile count=81234 sym=_ZN5felis2fw9Estimator6UpdateE...
 * With call=PREFIX (for an image without markers, such as the flight image under felis pil)
 * it also counts every call of the function whose symbol starts with PREFIX, callees and
 * interrupts taken meanwhile included: from its entry to the first instruction executed
 * again in the symbol that called it (so a recursive function is not supported). At exit:
 *   insncount: call=<symbol> n=1239 sum=... min=... max=...
 *   insncount: call_counts=<count of call 0>,<call 1>,...
 * Single vCPU only (the Cortex-M boards have one). */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
typedef struct qemu_info_t qemu_info_t;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t, struct qemu_plugin_tb*);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void* userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t, void* userdata);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t, qemu_plugin_vcpu_tb_trans_cb_t);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb*);
struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb*, size_t);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn*);
const char* qemu_plugin_insn_symbol(const struct qemu_plugin_insn*);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn*, enum qemu_plugin_op,
                                                void*, uint64_t);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn*, qemu_plugin_vcpu_udata_cb_t,
                                            enum qemu_plugin_cb_flags, void*);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t, qemu_plugin_udata_cb_t, void*);
void qemu_plugin_outs(const char*);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

enum { kMaxKinds = 8, kNameLen = 32 };

struct kind_stats {
  char name[kNameLen];
  char symbol[kNameLen + 16];
  uint64_t entry_pc; /* first instruction of bench_tag_<name>, once seen */
  uint64_t n, sum, min, max;
};

static uint64_t g_count;  /* instructions executed so far (inline counter) */
static uint64_t g_begin;  /* g_count at the last bench_begin entry */
static uint64_t g_region; /* length of the last closed region */
static bool g_region_valid;
static uint64_t g_begin_pc = UINT64_MAX, g_end_pc = UINT64_MAX;
static struct kind_stats g_kinds[kMaxKinds];
static int g_n_kinds;

enum { kMaxSyms = 1024 };
struct sym_count {
  const char* name;
  uint64_t count;
};
static bool g_in_region;
static int g_profile_top; /* 0: no profile */
static struct sym_count g_syms[kMaxSyms];
static int g_n_syms;
static struct sym_count g_sym_other = {"(other)", 0};

/* call=PREFIX: the calls of one function. */
static char g_call_prefix[256];
static const char* g_call_sym;           /* the matched symbol, once seen */
static uint64_t g_call_entry_pc = UINT64_MAX;
static const char* g_last_sym;           /* symbol of the last executed instruction */
static const char* g_call_caller;        /* while in a call: the symbol it returns to */
static bool g_in_call;
static uint64_t g_call_begin;
static uint64_t* g_call_counts;
static size_t g_n_calls, g_cap_calls;

/* Slot of a symbol name (QEMU's symbol strings live as long as the loaded ELF). */
static struct sym_count* sym_slot(const char* name) {
  if (name == NULL) name = "(no symbol)";
  for (int i = 0; i < g_n_syms; i++) {
    if (g_syms[i].name == name || strcmp(g_syms[i].name, name) == 0) return &g_syms[i];
  }
  if (g_n_syms == kMaxSyms) return &g_sym_other;
  g_syms[g_n_syms].name = name;
  return &g_syms[g_n_syms++];
}

static void on_insn_profile(unsigned int vcpu, void* u) {
  (void)vcpu;
  if (g_in_region) ((struct sym_count*)u)->count++;
}

static int by_count_desc(const void* a, const void* b) {
  const struct sym_count *x = a, *y = b;
  return x->count < y->count ? 1 : (x->count > y->count ? -1 : 0);
}

static void on_begin(unsigned int vcpu, void* u) {
  (void)vcpu;
  (void)u;
  g_begin = g_count;
  g_in_region = true;
}

static void on_end(unsigned int vcpu, void* u) {
  (void)vcpu;
  (void)u;
  g_region = g_count - g_begin;
  g_region_valid = true;
  g_in_region = false;
}

static void on_tag(unsigned int vcpu, void* u) {
  (void)vcpu;
  struct kind_stats* k = u;
  if (!g_region_valid) return;
  g_region_valid = false;
  if (k->n == 0 || g_region < k->min) k->min = g_region;
  if (g_region > k->max) k->max = g_region;
  k->sum += g_region;
  k->n++;
}

static void on_call_entry(unsigned int vcpu, void* u) {
  (void)vcpu;
  (void)u;
  if (g_in_call) return;
  g_in_call = true;
  g_call_begin = g_count;
  g_call_caller = g_last_sym;
}

/* Every instruction when call= is given (after on_call_entry on the entry instruction). */
static void on_insn_track(unsigned int vcpu, void* u) {
  (void)vcpu;
  const char* sym = u;
  if (g_in_call && sym == g_call_caller) {
    if (g_n_calls == g_cap_calls) {
      g_cap_calls = g_cap_calls ? 2 * g_cap_calls : 4096;
      g_call_counts = realloc(g_call_counts, g_cap_calls * sizeof *g_call_counts);
      if (g_call_counts == NULL) abort();
    }
    g_call_counts[g_n_calls++] = g_count - g_call_begin;
    g_in_call = false;
  }
  g_last_sym = sym;
}

/* Registers cb on insn if it is the entry instruction of symbol `want` (the first address
 * at which the symbol was seen is its entry: translation blocks start at function entries
 * when the function is called). */
static bool hook_entry(struct qemu_plugin_insn* insn, const char* sym, uint64_t pc,
                       const char* want, uint64_t* entry_pc, qemu_plugin_vcpu_udata_cb_t cb,
                       void* udata) {
  if (strcmp(sym, want) != 0) return false;
  if (*entry_pc == UINT64_MAX) *entry_pc = pc;
  if (*entry_pc != pc) return false;
  qemu_plugin_register_vcpu_insn_exec_cb(insn, cb, QEMU_PLUGIN_CB_NO_REGS, udata);
  return true;
}

static void tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  for (size_t i = 0; i < n; i++) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    /* Callbacks first, then the inline add: the snapshot excludes the marker's own entry
     * instruction consistently for every region (and calib measures the rest). */
    const char* sym = qemu_plugin_insn_symbol(insn);
    const uint64_t pc = qemu_plugin_insn_vaddr(insn);
    if (sym != NULL) {
      if (!hook_entry(insn, sym, pc, "bench_begin", &g_begin_pc, on_begin, NULL) &&
          !hook_entry(insn, sym, pc, "bench_end", &g_end_pc, on_end, NULL)) {
        for (int k = 0; k < g_n_kinds; k++) {
          if (hook_entry(insn, sym, pc, g_kinds[k].symbol, &g_kinds[k].entry_pc, on_tag,
                         &g_kinds[k])) {
            break;
          }
        }
      }
    }
    if (g_call_prefix[0] != '\0') {
      if (sym != NULL && strncmp(sym, g_call_prefix, strlen(g_call_prefix)) == 0) {
        if (g_call_sym == NULL) g_call_sym = sym;
        if (g_call_entry_pc == UINT64_MAX) g_call_entry_pc = pc;
        if (pc == g_call_entry_pc) {
          qemu_plugin_register_vcpu_insn_exec_cb(insn, on_call_entry, QEMU_PLUGIN_CB_NO_REGS,
                                                 NULL);
        }
      }
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_insn_track, QEMU_PLUGIN_CB_NO_REGS,
                                             (void*)sym);
    }
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &g_count, 1);
    if (g_profile_top > 0) {
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_insn_profile, QEMU_PLUGIN_CB_NO_REGS,
                                             sym_slot(sym));
    }
  }
}

static void at_exit(qemu_plugin_id_t id, void* u) {
  (void)id;
  (void)u;
  char line[512];
  for (int k = 0; k < g_n_kinds; k++) {
    const struct kind_stats* s = &g_kinds[k];
    snprintf(line, sizeof line, "insncount: kind=%.31s n=%llu sum=%llu min=%llu max=%llu\n",
             s->name, (unsigned long long)s->n, (unsigned long long)s->sum,
             (unsigned long long)(s->n ? s->min : 0), (unsigned long long)s->max);
    qemu_plugin_outs(line);
  }
  if (g_profile_top > 0) {
    qsort(g_syms, (size_t)g_n_syms, sizeof g_syms[0], by_count_desc);
    for (int i = 0; i < g_n_syms && i < g_profile_top; i++) {
      snprintf(line, sizeof line, "insncount: profile count=%llu sym=%.200s\n",
               (unsigned long long)g_syms[i].count, g_syms[i].name);
      qemu_plugin_outs(line);
    }
  }
  if (g_call_prefix[0] != '\0') {
    uint64_t sum = 0, lo = UINT64_MAX, hi = 0;
    for (size_t i = 0; i < g_n_calls; i++) {
      sum += g_call_counts[i];
      lo = g_call_counts[i] < lo ? g_call_counts[i] : lo;
      hi = g_call_counts[i] > hi ? g_call_counts[i] : hi;
    }
    snprintf(line, sizeof line, "insncount: call=%.200s n=%llu sum=%llu min=%llu max=%llu\n",
             g_call_sym ? g_call_sym : g_call_prefix, (unsigned long long)g_n_calls,
             (unsigned long long)sum, (unsigned long long)(g_n_calls ? lo : 0),
             (unsigned long long)hi);
    qemu_plugin_outs(line);
    qemu_plugin_outs("insncount: call_counts=");
    for (size_t i = 0; i < g_n_calls; i++) {
      snprintf(line, sizeof line, i ? ",%llu" : "%llu", (unsigned long long)g_call_counts[i]);
      qemu_plugin_outs(line);
    }
    qemu_plugin_outs("\n");
  }
  snprintf(line, sizeof line, "insncount: total=%llu\n", (unsigned long long)g_count);
  qemu_plugin_outs(line);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id,
                                                               const qemu_info_t* info, int argc,
                                                               char** argv) {
  (void)info;
  for (int i = 0; i < argc; i++) {
    if (strncmp(argv[i], "tag=", 4) == 0 && g_n_kinds < kMaxKinds) {
      struct kind_stats* k = &g_kinds[g_n_kinds++];
      snprintf(k->name, sizeof k->name, "%s", argv[i] + 4);
      snprintf(k->symbol, sizeof k->symbol, "bench_tag_%s", argv[i] + 4);
      k->entry_pc = UINT64_MAX;
    } else if (strncmp(argv[i], "call=", 5) == 0) {
      snprintf(g_call_prefix, sizeof g_call_prefix, "%s", argv[i] + 5);
    } else if (strncmp(argv[i], "profile=", 8) == 0) {
      g_profile_top = atoi(argv[i] + 8);
    } else {
      fprintf(stderr, "insncount: unknown argument '%s'\n", argv[i]);
      return -1;
    }
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, tb_trans);
  qemu_plugin_register_atexit_cb(id, at_exit, NULL);
  return 0;
}
