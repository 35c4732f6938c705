// No heap allocation inside a trial's step once it runs: a whole capture_tumble trial, emulated,
// with its files (timeseries.csv, contacts.csv, events.jsonl), through take-off, release,
// approach, close-in, the grasp and the hold, with every step's allocations counted.
//
// This is its own executable: it replaces malloc and its kin to count (operator new and Eigen's
// aligned allocation both end there), which would count every other suite's allocations too.
// Each allocation while counting takes a backtrace, which tells the project's allocations from
// FCL's (a frame inside libfcl) and names where the first ones came from when the test fails.
//
// What is allowed to allocate: the first steps (kWarmupSteps, while buffers find their size),
// and a step that records an event (its JSON text and the law's note are strings made for the
// event, a handful per trial). Every other step must allocate nothing of the project's. FCL
// allocates inside every narrowphase and distance query of a shape pair that it answers with
// libccd (GJK/MPR on box–cylinder and box–capsule pairs: two support objects per query, and
// the contacts' vector of its shape collider); those are counted and reported, not asserted.
#include <cxxabi.h>
#include <dlfcn.h>
#include <execinfo.h>
#include <gtest/gtest.h>
#include <link.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/trial.hpp"
#include "test_util.hpp"

namespace {

constexpr int kFrames = 24;
constexpr int kMaxTraces = 16;

struct Trace {
  void* frames[kFrames];
  int depth;
};

std::atomic<bool> g_counting{false};
std::atomic<long> g_project{0}, g_fcl{0};
bool g_in_hook = false;  // the trial runs on one thread: a plain flag guards re-entry
Trace g_traces[kMaxTraces];
int g_n_traces = 0;
Trace g_fcl_traces[kMaxTraces];  // FCL's, to name the functions that allocate
int g_n_fcl_traces = 0;

// The address ranges of libfcl's loaded segments (found once, before counting).
struct Range {
  std::uintptr_t begin, end;
};
Range g_fcl_ranges[8];
int g_n_fcl_ranges = 0;

int FindFcl(dl_phdr_info* info, std::size_t, void*) {
  if (info->dlpi_name == nullptr || std::strstr(info->dlpi_name, "libfcl") == nullptr) return 0;
  for (int i = 0; i < info->dlpi_phnum && g_n_fcl_ranges < 8; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_LOAD) continue;
    const std::uintptr_t b = info->dlpi_addr + ph.p_vaddr;
    g_fcl_ranges[g_n_fcl_ranges++] = {b, b + ph.p_memsz};
  }
  return 1;
}

// The caller of operator new is the first frame outside this file: an allocation of FCL's has
// it, or its caller, in libfcl (FCL's templates are instantiated there for double).
constexpr int kClassifyFrames = 8;

bool InFcl(void* const* frames, int depth) {
  for (int i = 0; i < depth; ++i) {
    const auto a = reinterpret_cast<std::uintptr_t>(frames[i]);
    for (int r = 0; r < g_n_fcl_ranges; ++r) {
      if (a >= g_fcl_ranges[r].begin && a < g_fcl_ranges[r].end) return true;
    }
  }
  return false;
}

void Count() {
  if (!g_counting.load(std::memory_order_relaxed) || g_in_hook) return;
  g_in_hook = true;
  void* frames[kClassifyFrames];
  const int depth = backtrace(frames, kClassifyFrames);
  if (InFcl(frames, depth)) {
    g_fcl.fetch_add(1, std::memory_order_relaxed);
    // Every 1000th: a sample of where in FCL, over the whole trial.
    if (g_fcl.load(std::memory_order_relaxed) % 1000 == 1 && g_n_fcl_traces < kMaxTraces) {
      Trace& t = g_fcl_traces[g_n_fcl_traces++];
      std::copy(frames, frames + depth, t.frames);
      t.depth = depth;
    }
  } else {
    g_project.fetch_add(1, std::memory_order_relaxed);
    if (g_n_traces < kMaxTraces) {
      Trace& t = g_traces[g_n_traces++];
      t.depth = backtrace(t.frames, kFrames);
    }
  }
  g_in_hook = false;
}

std::string Demangle(const char* symbol) {
  // backtrace_symbols: "file(mangled+offset) [address]"
  std::string s(symbol);
  const auto open = s.find('('), plus = s.find('+', open);
  if (open == std::string::npos || plus == std::string::npos || plus == open + 1) return s;
  const std::string mangled = s.substr(open + 1, plus - open - 1);
  int status = 0;
  char* d = abi::__cxa_demangle(mangled.c_str(), nullptr, nullptr, &status);
  std::string out = status == 0 && d ? d : mangled;
  std::free(d);
  return out;
}

// The first project frames of each recorded allocation (below the allocator and this hook).
std::string Where() {
  std::string out;
  for (int k = 0; k < g_n_traces; ++k) {
    char** names = backtrace_symbols(g_traces[k].frames, g_traces[k].depth);
    out += "allocation " + std::to_string(k + 1) + ":\n";
    int shown = 0;
    for (int i = 0; i < g_traces[k].depth && shown < 8; ++i) {
      const std::string f = Demangle(names[i]);
      if (f.find("zerog::") == std::string::npos && f.find("KDL::") == std::string::npos &&
          f.find("Eigen::") == std::string::npos && f.find("std::") == std::string::npos) {
        continue;
      }
      out += "    " + f.substr(0, 160) + "\n";
      ++shown;
    }
    std::free(names);
  }
  return out;
}

// The innermost frame inside FCL of each sampled FCL allocation, each distinct one once.
std::string FclAllocators() {
  std::vector<std::string> seen;
  for (int k = 0; k < g_n_fcl_traces; ++k) {
    char** names = backtrace_symbols(g_fcl_traces[k].frames, g_fcl_traces[k].depth);
    for (int i = 0; i < g_fcl_traces[k].depth; ++i) {
      if (!InFcl(&g_fcl_traces[k].frames[i], 1)) continue;
      const std::string f = Demangle(names[i]).substr(0, 200);
      if (std::find(seen.begin(), seen.end(), f) == seen.end()) seen.push_back(f);
      break;
    }
    std::free(names);
  }
  std::string out;
  for (const std::string& f : seen) out += "    " + f + "\n";
  return out;
}

}  // namespace

// Every heap allocation, C and C++ (operator new and Eigen's aligned allocation both end in
// these), goes through glibc's allocator under these names.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) noexcept {
  Count();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) noexcept {
  Count();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  Count();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) noexcept {
  Count();
  return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) noexcept {
  Count();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) noexcept {
  Count();
  *out = __libc_memalign(a, n);
  return *out ? 0 : ENOMEM;
}
void free(void* p) noexcept { __libc_free(p); }
}

namespace zerog {
namespace {

// Steps before counting: the first control ticks, the first log rows and the first file
// writes size their buffers there (0.1 s of a 20 s trial).
constexpr std::int64_t kWarmupSteps = 100;

struct StepCount {
  double t0_s;  // time before the step
  long project, fcl;
  bool in_contact, event;
};

void ExpectNoAllocationInTheSteps(const std::string& scene_file) {
  // A folder per scene: ctest runs the two tests below at once.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("zerog_allocation_test_" + std::filesystem::path(scene_file).stem().string());
  std::filesystem::remove_all(dir);
  const SceneSpec scene = LoadScene(test::ScenePath(scene_file));
  Trial trial(scene, dir);
  const std::filesystem::path events = dir / "events.jsonl";
  std::vector<StepCount> steps;
  steps.reserve(static_cast<std::size_t>(std::llround(scene.duration_s / scene.physics.dt_s)) + 1);
  {
    void* warm[4];
    backtrace(warm, 4);  // loads the unwinder before anything is counted
    dl_iterate_phdr(FindFcl, nullptr);
  }
  ASSERT_GT(g_n_fcl_ranges, 0) << "libfcl not found among the loaded objects";
  bool more = true;
  for (std::int64_t k = 0; more; ++k) {
    const double t0 = trial.time_s();
    const bool count = k >= kWarmupSteps;
    const long p0 = g_project.load(), f0 = g_fcl.load();
    const int traces0 = g_n_traces;
    const auto events0 = std::filesystem::file_size(events);
    g_counting.store(count);
    more = trial.Step();
    g_counting.store(false);
    // Every event is written (and flushed) in the step that records it.
    const bool event = std::filesystem::file_size(events) != events0;
    if (event) g_n_traces = traces0;  // an event's allocations are not the ones to show
    if (count) {
      steps.push_back(
          {t0, g_project.load() - p0, g_fcl.load() - f0, trial.contacts().in_contact(), event});
    }
  }
  // The window covered the grasp and a held target: contact for seconds, a confirmed capture.
  ASSERT_TRUE(trial.actors().captured_s().has_value()) << trial.status();
  long contact_steps = 0, project = 0, fcl = 0, event_steps = 0, event_allocations = 0;
  long bad_steps = 0;
  double first_bad_s = -1.0;
  for (const StepCount& s : steps) {
    contact_steps += s.in_contact ? 1 : 0;
    fcl += s.fcl;
    if (s.event) {
      ++event_steps;
      event_allocations += s.project;
      continue;
    }
    project += s.project;
    if (s.project > 0 && bad_steps++ == 0) first_bad_s = s.t0_s;
  }
  EXPECT_GT(contact_steps, 2000) << "the counted steps should hold the target for seconds";
  const double n = static_cast<double>(steps.size());
  std::printf(
      "counted %zu steps (%ld in contact): %.3f project allocations per step (%ld steps "
      "allocating, the first at t = %.3f s); %ld steps with events, %ld allocations in them; "
      "FCL (libccd queries): %.2f per step\n",
      steps.size(), contact_steps, project / n, bad_steps, first_bad_s, event_steps,
      event_allocations, fcl / n);
  std::printf("FCL allocates in:\n%s", FclAllocators().c_str());
  EXPECT_EQ(project, 0) << "the project allocates inside the step; the first allocations:\n"
                        << Where();
  std::filesystem::remove_all(dir);
}

TEST(Allocation, NoneInTheStepsOfACaptureWithFiles) {
  ExpectNoAllocationInTheSteps("capture_tumble.yaml");
}

// The same with the meshed panda: its convex hulls in the contact world and its self-collision
// check, which queries the wrist's pairs every arm tick.
TEST(Allocation, NoneInTheStepsOfAMeshedArmsCapture) {
  ExpectNoAllocationInTheSteps("capture_panda.yaml");
}

}  // namespace
}  // namespace zerog
