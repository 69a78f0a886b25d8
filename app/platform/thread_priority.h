// Background threads yield to the UI thread: lowers the calling thread's scheduling priority (Linux
// keeps a nice value per thread). The editor's workers (heat map, sweeps, structures) call it as
// they start, so on a 2-core machine llvmpipe's render threads and the UI thread get the cores
// first and the frames drawn while a worker computes stay short. No-op where unsupported.
#pragma once

namespace plab {

// `steps` nice levels below the thread's current one (at most 19).
void lowerThisThreadPriority(int steps = 5);

}  // namespace plab
