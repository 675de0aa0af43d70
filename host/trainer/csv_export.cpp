#include "trainer/csv_export.h"
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include "trainer/plain_number.h"

namespace gl::trainer {

const char* const kTrialsCsvHeader =
    "generation,gait,operator,parents,T_ms,phi1,psi1,phi2,psi2,phi3,psi3,phi4,psi4,phib,psib,L_mm,"
    "repeat,valid,reason,d_mm,v_mm_s,lpath_mm,w_mj,score";

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string trials_csv(const Journal& journal) {
    std::map<int, JournalGait> gaits;
    for (auto& g : journal.gaits()) gaits.emplace(g.gait, g);
    std::string out = std::string(kTrialsCsvHeader) + "\n";
    for (const auto& t : journal.trials()) {
        const JournalGait& g = gaits.at(t.label.gait);
        std::string row = std::to_string(g.generation) + "," + std::to_string(g.gait) + "," +
                          std::string(to_string(g.op)) + "," + join_parents(g.parents);
        for (std::size_t i = 0; i < kGeneCount; ++i) row += "," + plain_number(g.genes[i], 8);
        row += "," + std::to_string(t.label.repeat) + "," + (t.valid ? "1" : "0") + "," + csv_field(t.reason);
        if (t.valid) {
            for (double x : {t.d_mm, t.v_mm_s, t.lpath_mm, t.w_mj, t.score}) row += "," + plain_number(x, 8);
        } else {
            row += ",,,,,";
        }
        out += row + "\n";
    }
    return out;
}

void export_trials_csv(const Journal& journal, const std::string& csv_path) {
    const std::string text = trials_csv(journal);
    const std::string tmp = csv_path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error(tmp + ": cannot write");
    bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw std::runtime_error(tmp + ": write failed");
    std::filesystem::rename(tmp, csv_path);
}

}  // namespace gl::trainer
