// Peak resident memory, for bench --scaling's memory columns: how much of the machine a row
// held at its fullest, beside the llvmpipe comparator's process on the same draw.
#pragma once

namespace pt {

// Starts a new peak for this process: hands back to the system what malloc keeps unused
// (malloc_trim), then resets the kernel's high-water mark to the current resident size
// (writing 5 to /proc/self/clear_refs, Linux 4.0 and later). False where the kernel refuses:
// peak_rss_mib() is then the peak of the process's whole life.
bool reset_peak_rss();

// The peak resident memory since the last reset (VmHWM in /proc/self/status), in MiB; -1 when
// the system does not say.
double peak_rss_mib();

}  // namespace pt
