// The "What moves ρ_J" section of the report: the sensitivity study of
// docs/sensitivity.md, one 2d-hertz ensemble per setting, each varying one
// option of compress-demo from the preset. Read from what
// apps/compress-demo/sensitivity.sh copies (DIR/SETTING/ensemble.txt,
// run-rr/{run.txt,stages.csv} and, once a setting is complete, tables/*.csv),
// so the section shows a study in progress as well as a finished one.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "findings.hpp"
#include "report.hpp"

namespace forcenet::report {

struct SensitivityInput {
  std::filesystem::path dir;               // DIR: one subdirectory per setting
  const std::vector<System>* systems;      // the main systems, stages over the paper's ρ range
  const std::vector<Finding>* findings;    // their verdicts (the main result)
  Criteria criteria;
  double paper_rho_j = 0;                  // 2d-hertz, *paper*
};

// The findings judged with another ensemble in place of a main system.
struct Alternative {
  std::string label;              // what stands in, for the reader ("sensitivity setting mu-0 (500 particles)")
  std::string setting;            // the sensitivity setting's name ("preset", ...); empty for a size check
  std::vector<Finding> findings;  // in the order of the main result's
};

struct SensitivityResult {
  std::string markdown;                    // the section, starting with its "##" heading
  std::vector<Alternative> alternatives;  // every complete setting, in the section's order
};

// The section and the verdicts behind its findings table. Throws InputError
// naming the file for a setting whose files cannot be read.
SensitivityResult sensitivity_section(const SensitivityInput& in);

}  // namespace forcenet::report
