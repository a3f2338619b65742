#pragma once
/// \file batch.hpp
/// Runs many scenarios on several threads. Each run is independent (its own model, track and
/// workspace), results come back in the order of the input, and a failed run is recorded, not
/// thrown, so one bad scenario cannot spoil the rest. Results do not depend on `jobs`.

#include <functional>
#include <string>
#include <vector>

#include "simcar/run/run.hpp"

namespace simcar {

struct BatchItem {
  Scenario scenario;
  RunOptions options;  ///< out_dir per run (empty: write nothing)
};

struct BatchResult {
  bool ok = false;
  std::string error;  ///< the failure's message when !ok
  RunResult run;
};

/// Calls body(i) for i = 0..n-1 on up to `jobs` threads (<= 0: one per hardware thread), each
/// index once; returns when all are done. If a body throws, no further index starts, and the
/// first exception is rethrown once every thread has ended (the indices already started finish).
void parallel_for(int n, int jobs, const std::function<void(int)>& body);

/// Called after each run finishes (from the worker thread, serialised): done, total, failures.
using Progress = std::function<void(int done, int total, int failed)>;

/// jobs <= 0: one per hardware thread.
std::vector<BatchResult> run_batch(const std::vector<BatchItem>& items, int jobs, const Progress& progress = {});

}  // namespace simcar
