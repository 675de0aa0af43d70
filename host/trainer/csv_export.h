// DIR/trials.csv: one row per journaled trial attempt (valid or not), in journal order, header
// generation,gait,operator,parents,T_ms,phi1,psi1,phi2,psi2,phi3,psi3,phi4,psi4,phib,psib,L_mm,
// repeat,valid,reason,d_mm,v_mm_s,lpath_mm,w_mj,score
// Numbers in plain notation; measurements are empty for invalid attempts (not measured).
#pragma once
#include <string>
#include "trainer/journal.h"

namespace gl::trainer {

extern const char* const kTrialsCsvHeader;

// One CSV field (RFC 4180): as it is, or quoted with its quotes doubled when it holds a comma,
// a quote or a line break.
std::string csv_field(const std::string& s);

std::string trials_csv(const Journal& journal);
// Writes atomically (temporary file + rename) so a crash never leaves half a CSV.
void export_trials_csv(const Journal& journal, const std::string& csv_path);

}  // namespace gl::trainer
