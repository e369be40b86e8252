// Judgment files in and out of a store: judge import merges another file of judgments (the human
// judges' page export, another machine's judgments.jsonl, GPTEval3D's judgment file) into the
// store's, judge export writes the store's as GPTEval3D's file.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "reports/judgments.h"

namespace atlas {

/// What judge import did.
struct ImportResult {
  size_t read = 0;     ///< records in the file
  size_t added = 0;    ///< new to the store
  size_t already = 0;  ///< the same verdict on the same pictures was there
  std::string into;    ///< the store's judgments file
};

/// Merges `file` into STORE/judging/judgments.jsonl: a judgments.jsonl, or with `gpteval3d`
/// GPTEval3D's judgment file, whose records get the judge name `judge` ("gpteval3d" when empty).
/// Records already there with the same verdict on the same rows are skipped. Throws
/// std::invalid_argument naming the file when `store` is no results store, the file cannot be
/// read, or any of its lines is not a judgment record (nothing is imported then); `rejected`
/// (may be null) receives those lines' reasons.
ImportResult import_judgments(const std::string& store, const std::string& file, bool gpteval3d,
                              const std::string& judge, std::vector<std::string>* rejected = nullptr);

/// The judgments of STORE/judging/judgments.jsonl by `judge` (all when empty).
std::vector<Judgment> store_judgments(const std::string& store, const std::string& judge = "");

/// Writes `judge`'s judgments of the store (all when empty) as GPTEval3D's judgment file at `out`;
/// returns how many. Throws std::invalid_argument when there are none.
size_t export_gpteval3d(const std::string& store, const std::string& out, const std::string& judge);

}  // namespace atlas
