// parallelFor: the one thread pool of batch, evaluate and learn-valid. work(i) runs once for every
// i in [0, count), on up to `threads` threads (0: all cores), in any order; callers write results
// into slot i, so results come out in index order whatever the thread count. The first exception
// thrown by any work(i) stops the handing out of new indices and is rethrown on the calling
// thread once every thread has finished. progress(done, count), when given, is called under a
// lock at every 1% and at the end, with counts that never go back.
#pragma once

#include <functional>
#include <string>

namespace pipeline {

using ProgressCallback = std::function<void(int done, int count)>;

// The number of threads parallelFor uses: `requested` (0: all cores), at least 1, at most count.
int threadCount(int requested, int count);

void parallelFor(int count, int threads, const std::function<void(int)>& work,
                 const ProgressCallback& progress = {});

// A progress callback for `unit` ("augmentations") with the seconds since it was made: the bar of
// pipeline/progress.h on a terminal (parallelFor ends a bar an exception cut short), else its
// plain lines.
ProgressCallback progressBar(const std::string& unit);

}  // namespace pipeline
