// lowerThisThreadPriority (platform/thread_priority.h): setpriority on the thread's own id.
#include "platform/thread_priority.h"

#include <algorithm>
#include <cerrno>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace plab {

void lowerThisThreadPriority(int steps) {
#ifdef SYS_gettid
    const auto tid = static_cast<id_t>(syscall(SYS_gettid));
    errno = 0;
    const int current = getpriority(PRIO_PROCESS, tid);
    if (errno != 0) return;
    setpriority(PRIO_PROCESS, tid, std::min(current + steps, 19));  // failure leaves it as it was
#else
    (void)steps;
#endif
}

}  // namespace plab
