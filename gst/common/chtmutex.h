// SPDX-License-Identifier: LGPL-2.1-or-later
// Locks the compiler checks (clang's -Wthread-safety), as libcamera does it
// (include/libcamera/base/thread_annotations.h): a field says which mutex guards it
// (CHT_GUARDED_BY), a function which it needs held (CHT_REQUIRES), and reading or writing a
// guarded field without its lock is a build error in the thread-safety check
// (tests/check-thread-safety.sh). With other compilers the annotations are empty.
#pragma once

#include <mutex>

#if defined(__clang__)
#define CHT_TSA(x) __attribute__((x))
#else
#define CHT_TSA(x)
#endif

#define CHT_CAPABILITY(name) CHT_TSA(capability(name))
#define CHT_SCOPED_CAPABILITY CHT_TSA(scoped_lockable)
#define CHT_GUARDED_BY(mutex) CHT_TSA(guarded_by(mutex))
#define CHT_REQUIRES(...) CHT_TSA(requires_capability(__VA_ARGS__))
#define CHT_ACQUIRE(...) CHT_TSA(acquire_capability(__VA_ARGS__))
#define CHT_RELEASE(...) CHT_TSA(release_capability(__VA_ARGS__))
#define CHT_EXCLUDES(...) CHT_TSA(locks_excluded(__VA_ARGS__))
#define CHT_NO_THREAD_SAFETY_ANALYSIS CHT_TSA(no_thread_safety_analysis)

namespace chtgst
{

// std::mutex as a capability the analysis knows.
class CHT_CAPABILITY("mutex") Mutex
{
public:
    void lock() CHT_ACQUIRE() { mutex_.lock(); }
    void unlock() CHT_RELEASE() { mutex_.unlock(); }

private:
    std::mutex mutex_;
};

// std::lock_guard for a Mutex: held from construction to the end of the scope.
class CHT_SCOPED_CAPABILITY MutexLocker
{
public:
    explicit MutexLocker(Mutex &mutex) CHT_ACQUIRE(mutex)
        : mutex_(mutex)
    {
        mutex_.lock();
    }
    ~MutexLocker() CHT_RELEASE() { mutex_.unlock(); }
    MutexLocker(const MutexLocker &) = delete;
    MutexLocker &operator=(const MutexLocker &) = delete;

private:
    Mutex &mutex_;
};

} // namespace chtgst
