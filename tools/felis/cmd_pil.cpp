// SPDX-License-Identifier: MIT
// `felis pil --image ELF`: processor in the loop. The cross-compiled flight image
// (hal/cortexm/app/flight_main.cpp) runs on an emulated Cortex-M (qemu-system-arm, the MPS2
// board it was built for) and flies the Bullet plant over CAN frames: its slcan frame port
// (UART1, hal/cortexm/src/frame_port_slcan_uart.cpp) is joined to this process through a unix
// socket, and the plant is the lockstep plant of `felis plant --can IFACE --lockstep`
// (plant_lockstep.cpp) over an slcan link (plant_slcan.hpp) instead of a CAN socket. The
// landing is printed as `felis drop` prints it: with the table the image embeds and the same
// drop options, `felis pil --json` and `felis drop --policy TABLE --json` print the same bytes.
//
// QEMU: -M <machine> -nodefaults, UART0 (the image's text console) into a file in a private
// temporary directory, UART1 on a socket chardev that connects to this process, semihosting
// for the image's exit status. The machine comes from the image itself (the section
// .felis.qemu_machine its frame port writes), or --machine.
#include <elf.h>
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "drop_options.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "plant_options.hpp"
#include "plant_run.hpp"
#include "plant_slcan.hpp"

namespace felis::tools {
namespace {

namespace sc = hal::socketcan;

constexpr char kMachineSection[] = ".felis.qemu_machine";
constexpr char kBusName[] = "can0";      // the image's CAN port (and qemu's chardev id)
constexpr double kConnectTimeoutS = 10;  // qemu connects to the socket as it starts
constexpr double kExitTimeoutS = 10;     // the image prints its summary and exits after END
constexpr double kProgressEveryS = 2;

struct PilOptions {
  DropOptions drop;
  PlantOptions plant;
  std::string image, machine, qemu = "qemu-system-arm";
  int cpu = -2;  // -2: the CPU felis starts on; -1: no pinning
};

// Pins this process (and so the QEMU it starts) to one CPU. The lockstep run is a serial
// ping-pong, one byte at a time through QEMU's UART, so nothing runs in parallel anyway; but
// every byte wakes a thread, and on a loaded host a wake-up on the other core waits for that
// core (measured here at load 5-6 on 2 cores: 110-145 lockstep steps/s unpinned, 210-225 on
// one CPU). Without a CPU asked for, concurrent runs (ctest -j) spread over the CPUs: each
// takes the first CPU, from the one it runs on, whose lock file (/tmp/felis-pil-cpuN.lock)
// no other run holds; the lock is held until the process ends. Returns the CPU, or -1 when
// not pinned.
int PinToOneCpu(int requested) {
  if (requested == -1) return -1;
  int cpu = requested;
  if (cpu < 0) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    sched_getaffinity(0, sizeof allowed, &allowed);
    const int here = sched_getcpu();
    cpu = here;
    for (int i = 0; i < CPU_SETSIZE; ++i) {
      const int c = (here + i) % CPU_SETSIZE;
      if (!CPU_ISSET(c, &allowed)) continue;
      const std::string lock = "/tmp/felis-pil-cpu" + std::to_string(c) + ".lock";
      const int fd = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0) {
        cpu = c;  // fd stays open: the lock lasts as long as this run
        break;
      }
      if (fd >= 0) close(fd);
    }
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (cpu < 0 || sched_setaffinity(0, sizeof set, &set) != 0)
    throw std::runtime_error("--cpu " + std::to_string(cpu) + ": cannot run on that CPU (" +
                             strerror(errno) + ")");
  return cpu;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The QEMU machine an image names (its .felis.qemu_machine section), "" if none. Throws
// std::runtime_error when `path` is not a 32-bit little-endian ARM executable.
std::string ImageMachine(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error("--image " + path + ": no such file (build it: cmake --preset " +
                             "cortex-m4 && cmake --build --preset cortex-m4)");
  const std::string elf = ReadFile(path);
  Elf32_Ehdr eh{};
  if (elf.size() < sizeof eh || std::memcmp(elf.data(), ELFMAG, SELFMAG) != 0)
    throw std::runtime_error("--image " + path + ": not an ELF file");
  std::memcpy(&eh, elf.data(), sizeof eh);
  if (eh.e_ident[EI_CLASS] != ELFCLASS32 || eh.e_ident[EI_DATA] != ELFDATA2LSB ||
      eh.e_machine != EM_ARM || eh.e_type != ET_EXEC)
    throw std::runtime_error("--image " + path +
                             ": not a 32-bit ARM executable (a felis Cortex-M image is "
                             "build/cortex-m4/bin/felis-fw.elf)");
  const uint64_t sh_end = uint64_t{eh.e_shoff} + uint64_t{eh.e_shnum} * sizeof(Elf32_Shdr);
  if (eh.e_shentsize != sizeof(Elf32_Shdr) || sh_end > elf.size() || eh.e_shstrndx >= eh.e_shnum)
    return "";
  auto section = [&](size_t i) {
    Elf32_Shdr sh{};
    std::memcpy(&sh, elf.data() + eh.e_shoff + i * sizeof sh, sizeof sh);
    return sh;
  };
  const Elf32_Shdr names = section(eh.e_shstrndx);
  for (size_t i = 0; i < eh.e_shnum; ++i) {
    const Elf32_Shdr sh = section(i);
    const uint64_t name_at = uint64_t{names.sh_offset} + sh.sh_name;
    if (name_at + sizeof kMachineSection > elf.size() ||
        std::memcmp(elf.data() + name_at, kMachineSection, sizeof kMachineSection) != 0)
      continue;
    if (uint64_t{sh.sh_offset} + sh.sh_size > elf.size()) return "";
    return std::string(elf.c_str() + sh.sh_offset, strnlen(elf.c_str() + sh.sh_offset, sh.sh_size));
  }
  return "";
}

// `name` if it contains a '/', else its first match in PATH; "" if not executable.
std::string FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

// A private directory for the socket and the console, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/felis-pil-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error("cannot create a temporary directory: " +
                               std::string(strerror(errno)));
    path_ = pattern;
  }
  ~TempDir() {
    for (const char* f : {"can0.sock", "console.txt", "qemu.stderr"})
      unlink((path_ + "/" + f).c_str());
    rmdir(path_.c_str());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string File(const char* name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// QEMU's option parser splits at commas; a comma in a value is written twice.
std::string QemuValue(const std::string& v) {
  std::string out;
  for (char c : v) {
    out += c;
    if (c == ',') out += ',';
  }
  return out;
}

// The qemu-system-arm child: killed (and reaped) when this object goes, and by the kernel if
// felis itself dies first.
class Qemu {
 public:
  Qemu(const std::vector<std::string>& argv, const std::string& stderr_path) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::fflush(nullptr);
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork: " + std::string(strerror(errno)));
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      const int null = open("/dev/null", O_RDWR);
      const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (null >= 0) {
        dup2(null, STDIN_FILENO);
        dup2(null, STDOUT_FILENO);
      }
      if (err >= 0) dup2(err, STDERR_FILENO);
      execv(args[0], args.data());
      _exit(127);
    }
  }
  ~Qemu() {
    if (running()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Qemu(const Qemu&) = delete;
  Qemu& operator=(const Qemu&) = delete;

  // True while the process runs (reaps it when it has ended).
  bool running() {
    if (done_) return false;
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) != pid_) return true;
    done_ = true;
    status_ = st;
    return false;
  }
  // Waits up to timeout_s for the process to end; false if it still runs.
  bool Wait(double timeout_s) {
    const int64_t end = sc::MonotonicNs() + static_cast<int64_t>(timeout_s * 1e9);
    while (running()) {
      if (sc::MonotonicNs() >= end) return false;
      usleep(10000);
    }
    return true;
  }
  void Kill() {
    if (running()) kill(pid_, SIGKILL);
    Wait(5);
  }
  // "exit status N" / "killed by signal N" (after the process ended).
  std::string How() const {
    if (WIFEXITED(status_)) return "exit status " + std::to_string(WEXITSTATUS(status_));
    if (WIFSIGNALED(status_)) return "killed by signal " + std::to_string(WTERMSIG(status_));
    return "status " + std::to_string(status_);
  }
  int exit_status() const { return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  int status_ = 0;
};

int ListenUnix(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path)
    throw std::runtime_error(path + ": socket path too long (set TMPDIR to a shorter directory)");
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0 || bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 ||
      listen(fd, 1) != 0) {
    const std::string why = strerror(errno);
    if (fd >= 0) close(fd);
    throw std::runtime_error(path + ": cannot listen: " + why);
  }
  return fd;
}

// Accepts QEMU's connection; -1 if QEMU ended or did not connect within timeout_s.
int AcceptFrom(int listen_fd, Qemu& qemu, double timeout_s) {
  const int64_t end = sc::MonotonicNs() + static_cast<int64_t>(timeout_s * 1e9);
  while (sc::MonotonicNs() < end && qemu.running()) {
    const int fd = accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd >= 0) return fd;
    usleep(5000);
  }
  return -1;
}

std::string Indented(const std::string& text) {
  std::string out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out += "\n    " + line;
  }
  return out.empty() ? "\n    (nothing)" : out;
}

// The console's lines without carriage returns.
std::vector<std::string> ConsoleLines(const std::string& path) {
  std::vector<std::string> lines;
  std::stringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

}  // namespace

CommandAction AddPilCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<PilOptions>();
  app.add_option("--image", o->image,
                 "the Cortex-M flight image (e.g. build/cortex-m4/bin/felis-fw.elf); it flies "
                 "the table it embeds")
      ->required();
  app.add_option("--machine", o->machine,
                 "QEMU machine (default: the one the image was built for, e.g. mps2-an386)");
  app.add_option("--qemu", o->qemu, "qemu-system-arm to run")->capture_default_str();
  app.add_option("--cpu", o->cpu,
                 "run felis and QEMU on this one CPU (default: the CPU felis starts on; -1: "
                 "leave it to the scheduler); a lockstep run over a UART is a serial ping-pong, "
                 "twice as fast on one CPU of a loaded host")
      ->check(CLI::Range(-1, 4095));
  AddDropOptions(app, &o->drop);
  CLI::Option* at = AddPlantOptions(app, &o->plant);
  return [&common, o, at]() {
    PlantOptions& po = o->plant;
    po.lockstep = true;  // the image's port is clocked by the simulator
    CheckPlantOptions(&po, at);
    po.drop = DropSetupOf(o->drop);
    po.fault_seed = o->drop.seed;
    const sim::RobotParams params = DropParams(common, o->drop);

    const std::string named = ImageMachine(o->image);
    const std::string machine = o->machine.empty() ? named : o->machine;
    if (machine.empty())
      throw std::runtime_error("--image " + o->image + " names no QEMU machine (no " +
                               kMachineSection +
                               " section: an image without the slcan frame port?); pass "
                               "--machine mps2-an386 or mps2-an385");
    const std::string qemu_path = FindProgram(o->qemu);
    if (qemu_path.empty())
      throw std::runtime_error(o->qemu +
                               ": not found or not executable (install qemu-system-arm, or "
                               "pass --qemu PATH)");

    const int cpu = PinToOneCpu(o->cpu);
    const TempDir dir;
    const std::string sock = dir.File("can0.sock"), console = dir.File("console.txt"),
                      qemu_err = dir.File("qemu.stderr");
    const int listen_fd = ListenUnix(sock);
    std::vector<std::string> argv = {qemu_path,    "-M",       machine, "-nodefaults",
                                     "-nographic", "-monitor", "none"};
    auto add = [&argv](std::initializer_list<std::string> args) { argv.insert(argv.end(), args); };
    add({"-chardev", "file,id=console,path=" + QemuValue(console),  // UART0: the text console
         "-serial", "chardev:console"});
    add({"-chardev", "socket,id=" + std::string(kBusName) + ",path=" + QemuValue(sock), "-serial",
         "chardev:" + std::string(kBusName)});              // UART1: the slcan frame port
    add({"-semihosting-config", "enable=on,target=native",  // the image's exit status
         "-kernel", o->image});
    std::string cmdline;
    for (const std::string& a : argv) cmdline += (cmdline.empty() ? "" : " ") + a;
    std::fprintf(stderr, "pil: %s on %s (slcan over UART1)%s\n", o->image.c_str(), machine.c_str(),
                 cpu >= 0 ? (", CPU " + std::to_string(cpu)).c_str() : "");
    const int64_t t0 = sc::MonotonicNs();
    Qemu qemu(argv, qemu_err);
    // Every failure from here on shows what the image and QEMU said.
    auto failure = [&](const std::string& what) {
      if (qemu.running()) qemu.Wait(1.0);  // a crashing image may still be printing
      qemu.Kill();
      return std::runtime_error(what + " (qemu " + qemu.How() + ")\n  qemu: " + cmdline +
                                "\n  image console (UART0):" + Indented(ReadFile(console)) +
                                "\n  qemu stderr:" + Indented(ReadFile(qemu_err)));
    };
    const int fd = AcceptFrom(listen_fd, qemu, kConnectTimeoutS);
    close(listen_fd);
    if (fd < 0)
      throw failure(qemu.running() ? "QEMU did not connect to the slcan socket within " +
                                         std::to_string(static_cast<int>(kConnectTimeoutS)) + " s"
                                   : "QEMU ended before connecting to the slcan socket");
    SlcanStreamLink link(fd, kBusName);
    int64_t last_progress = sc::MonotonicNs(), t_first_step = 0;
    po.on_step = [&](uint32_t step) {
      const int64_t now = sc::MonotonicNs();
      if (step == 0) {
        t_first_step = now;
        const std::vector<std::string> lines = ConsoleLines(console);
        std::fprintf(stderr, "pil: %s\n",
                     lines.empty() ? "(no console line yet)" : lines[0].c_str());
      } else if (static_cast<double>(now - last_progress) >= kProgressEveryS * 1e9) {
        last_progress = now;
        std::fprintf(stderr, "pil: step %u (%.2f s plant time), %.1f s wall\n", step, step / 1000.0,
                     static_cast<double>(now - t0) / 1e9);
      }
    };
    PlantRun run;
    int64_t t_end = 0;
    try {
      run = RunLockstep(params, po, link);
      t_end = sc::MonotonicNs();
    } catch (const std::exception& e) {
      qemu.Wait(1.0);  // an image that stopped has usually ended by now
      throw failure(std::string(qemu.running()
                                    ? "the lockstep run failed: "
                                    : "the image stopped before the end of its flight: ") +
                    e.what());
    }
    if (!qemu.Wait(kExitTimeoutS))
      throw failure("the image did not exit within " +
                    std::to_string(static_cast<int>(kExitTimeoutS)) + " s of CONTROL end");
    const std::vector<std::string> lines = ConsoleLines(console);
    if (qemu.exit_status() != 0) throw failure("the image did not finish its flight");
    // The fall: first SYNC to CONTROL end; the boot (QEMU start, the image's hello) before it.
    const double boot_s = static_cast<double>(t_first_step - t0) / 1e9;
    const double fall_s = static_cast<double>(t_end - t_first_step) / 1e9;
    const double frames = run.bus.value("frames_sent", 0.0) + run.bus.value("frames_received", 0.0);
    const double steps = run.bus.value("plant_time_s", 0.0) * 1000.0;
    std::fprintf(stderr, "pil: %s\n", lines.empty() ? "(no summary)" : lines.back().c_str());
    std::fprintf(stderr,
                 "pil: %.0f lockstep steps in %.2f s wall (boot %.2f s): %.0f steps/s; %.0f frames "
                 "(%llu bytes out, %llu in over slcan): %.0f frames/s\n",
                 steps, fall_s, boot_s, steps / fall_s, frames,
                 static_cast<unsigned long long>(link.bytes_sent()),
                 static_cast<unsigned long long>(link.bytes_received()), frames / fall_s);
    const int status = PrintLanding(run.landing, o->drop, params);
    return run.cut_short ? 0 : status;
  };
}

}  // namespace felis::tools
