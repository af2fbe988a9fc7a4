#pragma once
// The one parallel loop of the project: contiguous chunks over threads, errors carried back.
#include <cstddef>
#include <functional>

namespace fluorosim {

// Threads to use for a request (requested when > 0, else the hardware's).
int resolveThreads(int requested);

// Runs fn(begin, end) over [0, n) split in contiguous chunks of ceil(n / threads) across threads
// (the calling thread takes chunks too, with the threads of a persistent pool; one thread runs fn(0, n)
// inline; a chunk never depends on which thread runs it). The first exception a chunk
// throws is rethrown here after every worker has joined.
void parallelFor(int threads, size_t n, const std::function<void(size_t, size_t)>& fn);

}  // namespace fluorosim
