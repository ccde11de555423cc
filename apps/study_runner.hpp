// Running a study: each case is a child `cspm run` into OUTDIR/cases/<hash>/, up to `jobs` at a
// time; a case whose summary.json is there is cached (the hash covers deck, sets and version).
#pragma once

#include <string>
#include <vector>

#include "study_spec.hpp"

namespace cspm::study {

struct Options {
  std::string out_dir;      // study.csv, charts, cases/
  std::string program;      // the cspm executable run for each case
  int jobs = 1;             // cases run at once
  int threads_per_job = 0;  // 0: the study file's threads_per_job
  bool force = false;       // rerun cached cases
  bool dry_run = false;     // list the cases, run nothing
  bool charts = true;       // call plot_study.py at the end
};

/// The case's cache key: FNV-1a 64 of the cspm version and the resolved deck (every key after the
/// overrides), as 16 hex digits.
std::string case_hash(const Case& c);

/// Runs (or lists) the study; returns the process exit code. InputError for a bad case.
int run_study(const Spec& spec, const Options& options);

}  // namespace cspm::study
