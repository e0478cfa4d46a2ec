// Buffer allocation for tensors, with a size-keyed cache.
//
// Training repeats the same shapes every step, so freed buffers are kept per
// element count and handed out again instead of going back to malloc (large
// blocks would otherwise be mmap'ed and page-faulted on every step). The cache
// is bounded; set MOTION_NO_BUFFER_CACHE=1 to disable it (sanitizer runs).
#pragma once

#include <cstddef>
#include <memory>

namespace motion {

template <typename T>
std::shared_ptr<T[]> allocate_storage(int64_t count);

// Sets glibc's malloc, for the whole process, to keep freed blocks below
// 32 MiB in the heap (up to 256 MiB free at its top) instead of unmapping
// them. A training step frees megabytes of temporaries besides tensors
// (gather indices, broadcast indices) and by default the next step faults
// every page in again: a third of a generator step at batch 64 (perf). The
// trainers call it; a server that only serves leaves malloc's defaults.
void keep_freed_memory_in_the_heap();

// Undoes keep_freed_memory_in_the_heap (glibc's default thresholds again),
// drops the buffer cache and hands the heap's free pages back to the system
// (malloc_trim): what a server calls when a training job has ended.
void return_freed_memory_to_the_system();

// Bytes currently held in the cache (not in use by any tensor), every
// thread's own buffers included.
std::size_t storage_cache_bytes();
// Drops every buffer of the shared cache and the calling thread's own; other
// threads keep theirs (at most 512 KiB each) until they reuse them or exit.
void storage_cache_clear();
// Caps the bytes the cache keeps (default 1 GiB); buffers freed beyond it go
// back to the allocator, and a lower cap frees the excess at once (of the
// shared cache, then of the calling thread's own buffers). A server
// that sees many distinct tensor sizes (raw trials of any length) sets a
// small cap so its memory stays bounded.
void storage_cache_set_limit(std::size_t bytes);

}  // namespace motion
