// How much memory this process may use, and sizes in bytes as people write
// them. Requests whose size is known in advance (a collocation mesh, the
// samples of a simulation) are estimated and refused before anything is
// allocated when they exceed a budget; results that grow while they are
// computed (a branch with a large step budget, a simulation that runs
// until it settles) count what they keep and stop at the budget with what
// they have. Sizes are doubles: products of user-given counts cannot
// overflow, and a byte count is exact to 2^53.
#pragma once

#include <optional>
#include <string>

namespace bifctl {

// What the machine and the process's limits allow, in bytes; infinity
// where there is no limit.
struct MachineMemory {
  double physical = 0.0;       // MemTotal (or the physical pages)
  double available = 0.0;      // MemAvailable when the process started
  double address_space = 0.0;  // RLIMIT_AS (soft)
  double control_group = 0.0;  // the memory limit of the process's cgroup (v2 or v1)
  // The most one allocation can get now: the least of available memory, the
  // address-space limit and the cgroup limit.
  double Usable() const;
};

// Read from /proc and /sys once per process (later calls return the same).
const MachineMemory& QueryMachineMemory();

// The default memory budget: half the physical memory, and no more than
// 90% of what is usable (Usable()).
double DefaultMemoryBudget();

// Requests up to this size fit on any machine bifctl runs on: a budget that
// is the machine's default reads the machine's figures (a few system
// calls, about 0.1 ms) only for larger ones, so that ordinary runs never do.
inline constexpr double kAlwaysAvailable = 64e6;

// The memory a result may take: a number of bytes, or the machine's
// default (DefaultMemoryBudget), either of them shared (Share) or with some
// of it spent already (Less).
class MemoryBudget {
 public:
  MemoryBudget() = default;  // the machine's default
  static MemoryBudget Bytes(double bytes);
  // `fraction` of what is left of this budget.
  MemoryBudget Share(double fraction) const;
  // This budget with `bytes` of it spent.
  MemoryBudget Less(double bytes) const;
  // Whether `bytes` more fit.
  bool Fits(double bytes) const;
  // What is left, in bytes (for the default: read from the machine).
  double bytes() const;
  bool is_default() const { return total_ == 0.0; }
  // Positive bytes and a positive share.
  bool IsValid() const;

 private:
  // What is left: total_ fraction_ - spent_ (total_ 0: DefaultMemoryBudget()).
  double total_ = 0.0;
  double fraction_ = 1.0;
  double spent_ = 0.0;
};

// In words: "900 bytes", "12.3 KB", "320 MB", "1.5 GB" (decimal units).
std::string FormatBytes(double bytes);

// "2G", "1.5GB", "500M", "500MB", "64K", "4GiB", "1048576" (bytes); k/M/G/T
// are decimal, Ki/Mi/Gi/Ti binary. nullopt when malformed, not finite or
// not positive.
std::optional<double> ParseByteSize(const std::string& text);

// What a heap block of `bytes` costs malloc (its header and rounding to 16
// bytes, 32 at least) plus Eigen's alignment slack: for estimates of many
// small blocks.
double HeapBlockBytes(double bytes);

}  // namespace bifctl
