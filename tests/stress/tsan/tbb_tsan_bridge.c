/* Makes the synchronisation inside Debian's libtbb (not built with
 * ThreadSanitizer) visible to ThreadSanitizer, for scripts/tsan.sh.
 *
 * Loaded with LD_PRELOAD into a program built with -fsanitize=thread, and
 * named as libtbb's ITT collector (INTEL_LIBITTNOTIFY64, with
 * INTEL_ITTNOTIFY_GROUPS=sync,fsync), it does two things:
 *  - libtbb's own ITT notifications (its task pools, mailboxes and locks call
 *    __itt_sync_releasing / __itt_sync_acquired) become TSan release and
 *    acquire on the same address, so a task handed from one thread to
 *    another is seen as handed over;
 *  - the end of a parallel algorithm: libtbb's execute_and_wait and wait
 *    return once the wait_context's reference count reaches zero, which the
 *    workers decrement with an atomic read-modify-write in the (instrumented)
 *    header code; an acquire on that counter after the call tells TSan that
 *    everything the workers did happens before what the caller does next.
 * Without it every result a worker writes and the caller reads afterwards is
 * reported as a race. It adds no synchronisation the real program lacks. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdint.h>

void __tsan_acquire(void* addr);
void __tsan_release(void* addr);

/* ITT collector interface (version 2: bind by name). */
const char* __itt_api_version(void) { return "ITT-API-Version 2"; }
void __itt_sync_acquired(void* addr) { __tsan_acquire(addr); }
void __itt_sync_releasing(void* addr) { __tsan_release(addr); }
void __itt_fsync_acquired(void* addr) { __tsan_acquire(addr); }
void __itt_fsync_releasing(void* addr) { __tsan_release(addr); }

/* tbb::detail::d1::wait_context is { uint64_t version_and_traits;
 * std::atomic<uint64_t> ref_count; } (oneapi/tbb/detail/_task.h). */
static void* ref_count_of(void* wait_context) { return (char*)wait_context + sizeof(uint64_t); }

typedef void (*execute_and_wait_fn)(void*, void*, void*, void*);
typedef void (*wait_fn)(void*, void*);

/* tbb::detail::r1::execute_and_wait(task&, task_group_context&, wait_context&, task_group_context&) */
void _ZN3tbb6detail2r116execute_and_waitERNS0_2d14taskERNS2_18task_group_contextERNS2_12wait_contextES6_(
    void* task, void* task_context, void* wait_context, void* wait_group_context) {
  static execute_and_wait_fn real = 0;
  if (!real)
    real = (execute_and_wait_fn)dlsym(
        RTLD_NEXT, "_ZN3tbb6detail2r116execute_and_waitERNS0_2d14taskERNS2_18task_group_contextERNS2_12wait_contextES6_");
  real(task, task_context, wait_context, wait_group_context);
  __tsan_acquire(ref_count_of(wait_context));
}

/* tbb::detail::r1::wait(wait_context&, task_group_context&) */
void _ZN3tbb6detail2r14waitERNS0_2d112wait_contextERNS2_18task_group_contextE(void* wait_context, void* context) {
  static wait_fn real = 0;
  if (!real) real = (wait_fn)dlsym(RTLD_NEXT, "_ZN3tbb6detail2r14waitERNS0_2d112wait_contextERNS2_18task_group_contextE");
  real(wait_context, context);
  __tsan_acquire(ref_count_of(wait_context));
}
