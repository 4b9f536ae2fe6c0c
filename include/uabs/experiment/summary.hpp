#pragma once
/// \file summary.hpp
/// Tables over seeds from a run folder: per method, mean packets per episode over all
/// tasks and over tasks i >= 10 (mean +- std over seeds), the ratio to the greedy
/// reference, a paired comparison of the baseline (experiment.baseline, CoMPS by default)
/// against every other method (per-seed differences, wins, exact sign-flip permutation
/// p-value), and per-task curves.

#include <filesystem>
#include <vector>

#include "uabs/core/config_fields.hpp"

namespace uabs::experiment {

/// Two-sided p-value of the paired sign-flip permutation test of mean(d) = 0: exact
/// (all 2^n sign patterns) for n <= 20, else 200000 random patterns with a fixed seed.
double signFlipPValue(const std::vector<double>& differences);

/// Reads every finished pair of `out` and returns the summary.
config::Json summarize(const std::filesystem::path& out, int skip_tasks = 10);

/// Writes summary.json and summary.md into `out`.
void writeSummary(const std::filesystem::path& out, int skip_tasks = 10);

}  // namespace uabs::experiment
