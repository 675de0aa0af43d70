#include "trainer/genes.h"
#include <charconv>
#include <cmath>
#include <stdexcept>
#include "config/named_gaits.h"
#include "trainer/plain_number.h"

namespace gl::trainer {

Genes named_gait(std::string_view name) {
    const config::NamedGait* n = config::find_named_gait(name);
    if (!n) {
        std::string known;
        for (const auto& g : config::named_gaits()) known += (known.empty() ? "" : ", ") + std::string(g.name);
        throw std::invalid_argument("unknown gait name '" + std::string(name) + "' (known: " + known + ")");
    }
    Genes g;
    g.v = n->genes;
    return g;
}

void check_validity(const Genes& g) {
    for (std::size_t i = 0; i < kGeneCount; ++i) {
        const double x = g[i];
        const std::string name(config::kGeneNames[i]);
        if (!std::isfinite(x)) throw std::invalid_argument("gene " + name + " is not a finite number");
        bool ok;
        const char* range;
        if (i == config::kT) {
            ok = x >= 100 && x <= 5000;
            range = "[100, 5000] ms";
        } else if (i == config::kL) {
            ok = x >= 0 && x <= 60;
            range = "[0, 60] mm";
        } else if (config::is_phase(i)) {
            ok = x >= 0 && x < 1;
            range = "[0, 1)";
        } else {
            ok = x >= 0 && x <= 1;
            range = "[0, 1]";
        }
        if (!ok) throw std::invalid_argument("gene " + name + " = " + plain_number(x) + " outside " + range);
    }
}

Genes parse_gene_string(std::string_view text) {
    auto trim = [](std::string_view s) {
        while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
        while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
        return s;
    };
    text = trim(text);
    if (text.find(',') == std::string_view::npos) return named_gait(text);
    Genes g;
    std::size_t count = 0, pos = 0;
    while (true) {
        std::size_t comma = text.find(',', pos);
        std::string_view field =
            trim(text.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
        if (count >= kGeneCount) throw std::invalid_argument("gait '" + std::string(text) + "': more than 12 genes");
        const std::string name(config::kGeneNames[count]);
        double x = 0;
        auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), x);
        if (field.empty() || ec != std::errc() || end != field.data() + field.size())
            throw std::invalid_argument("gene " + std::to_string(count + 1) + " (" + name + "): '" +
                                        std::string(field) + "' is not a number");
        g[count++] = x;
        if (comma == std::string_view::npos) break;
        pos = comma + 1;
    }
    if (count != kGeneCount)
        throw std::invalid_argument(
            "gait '" + std::string(text) + "': " + std::to_string(count) +
            " genes, expected 12 (T_ms,phi1,psi1,phi2,psi2,phi3,psi3,phi4,psi4,phib,psib,L_mm)");
    check_validity(g);
    return g;
}

std::string format_genes(const Genes& g) {
    std::string s;
    for (std::size_t i = 0; i < kGeneCount; ++i) s += (i ? "," : "") + plain_number(g[i], 10);
    return s;
}

Gait to_firmware_gait(const Genes& g) {
    Gait out{};
    out.period_ms = static_cast<float>(g.T_ms());
    for (std::size_t limb = 0; limb < 5; ++limb) {
        out.phase[limb] = static_cast<float>(g.phase(limb));
        out.duty[limb] = static_cast<float>(g.duty(limb));
    }
    out.stride_mm = static_cast<float>(g.L_mm());
    return out;
}

}  // namespace gl::trainer
