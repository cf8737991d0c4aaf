/* Heap allocation counter for the Godot benchmarks, loaded with LD_PRELOAD by tests/godot/run.sh.
 *
 * Godot's OS.get_static_memory_usage() sees only the engine's own allocator, not the extension's
 * operator new (libstdc++ -> malloc). Interposing malloc sees both, in every thread: each call
 * adds one to a counter in a file mapped shared (AXIS_ALLOC_COUNTER names it), which a test reads
 * with FileAccess while it runs: 8 bytes for the main thread's allocations, then 8 for every other
 * thread's (the receive thread, the simulator). A test subtracts two windows of the same length
 * (modifiers active, then inactive), so the engine's own allocations cancel out.
 *
 * Godot opens extensions with RTLD_DEEPBIND, which binds the extension's malloc (and libstdc++'s
 * operator new under it) to libc's ahead of this library: dlopen() here drops that flag, so that
 * the extension's allocations are counted too. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

extern void* __libc_malloc(size_t size);
extern void* __libc_calloc(size_t count, size_t size);
extern void* __libc_realloc(void* pointer, size_t size);
extern void* __libc_memalign(size_t alignment, size_t size);

static uint64_t early_counts[2]; /* until the constructor mapped the file */
static uint64_t* counts = early_counts;
/* initial-exec: reading it never calls __tls_get_addr, which may itself allocate. */
static __thread __attribute__((tls_model("initial-exec"))) int thread_kind = -1;

__attribute__((constructor)) static void map_counter(void) {
    const char* path = getenv("AXIS_ALLOC_COUNTER");
    if (path == NULL) {
        return;
    }
    int fd = open(path, O_RDWR | O_CREAT | O_TRUNC, 0600);
    if (fd < 0) {
        return;
    }
    if (ftruncate(fd, 4096) == 0) {
        void* mapped = mmap(NULL, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
        if (mapped != MAP_FAILED) {
            counts = (uint64_t*)mapped;
        }
    }
    close(fd);
    /* Processes this one starts (a benchmark's viewers) inherit the environment: preloaded, they
     * would open the same file with O_TRUNC while it is mapped here (SIGBUS on the next count)
     * and add their own allocations. They run without the counter. AXIS_ALLOC_COUNTER stays:
     * the test reads the file it names. */
    unsetenv("LD_PRELOAD");
}

static void count(void) {
    if (thread_kind < 0) {
        /* The main thread's id is the process id: known before this library's constructor runs,
         * which comes after the constructors of the libraries it does not depend on (libstdc++'s
         * allocates), so the main thread must not be taken from there. */
        thread_kind = (pid_t)syscall(SYS_gettid) == getpid() ? 0 : 1;
    }
    __atomic_fetch_add(&counts[thread_kind], 1, __ATOMIC_RELAXED);
}

void* malloc(size_t size) {
    count();
    return __libc_malloc(size);
}

void* calloc(size_t n, size_t size) {
    count();
    return __libc_calloc(n, size);
}

void* realloc(void* pointer, size_t size) {
    count();
    return __libc_realloc(pointer, size);
}

void* memalign(size_t alignment, size_t size) {
    count();
    return __libc_memalign(alignment, size);
}

void* aligned_alloc(size_t alignment, size_t size) {
    count();
    return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, size_t alignment, size_t size) {
    count();
    void* p = __libc_memalign(alignment, size);
    if (p == NULL) {
        return ENOMEM;
    }
    *out = p;
    return 0;
}

void* dlopen(const char* file, int mode) {
    static void* (*real_dlopen)(const char*, int);
    if (real_dlopen == NULL) {
        real_dlopen = (void* (*)(const char*, int))dlsym(RTLD_NEXT, "dlopen");
    }
    return real_dlopen(file, mode & ~RTLD_DEEPBIND);
}
