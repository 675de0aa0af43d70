#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include "config/session_file.h"
#include "trainer/plain_number.h"
#include "trainer/track.h"

namespace gl::trainer {
namespace {

std::vector<std::string_view> split_commas(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t pos = 0;
    while (true) {
        std::size_t c = line.find(',', pos);
        std::string_view f = line.substr(pos, c == std::string_view::npos ? std::string_view::npos : c - pos);
        while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
        while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
        out.push_back(f);
        if (c == std::string_view::npos) break;
        pos = c + 1;
    }
    return out;
}

}  // namespace

Track read_track_csv(const std::string& path) { return parse_track_csv(config::read_text_file(path), path); }

Track parse_track_csv(const std::string& text, const std::string& source) {
    Track track;
    int col_t = -1, col_x = -1, col_y = -1, col_valid = -1, col_reason = -1;
    std::size_t columns = 0;
    bool header_seen = false;
    std::size_t pos = 0;
    int line_no = 0;
    auto fail = [&](const std::string& msg) -> std::runtime_error {
        return std::runtime_error(source + ":" + std::to_string(line_no) + ": " + msg);
    };
    while (pos <= text.size()) {
        std::size_t nl = text.find('\n', pos);
        std::string_view line(text.data() + pos, (nl == std::string::npos ? text.size() : nl) - pos);
        pos = nl == std::string::npos ? text.size() + 1 : nl + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
        auto fields = split_commas(line);
        if (!header_seen) {
            for (std::size_t i = 0; i < fields.size(); ++i) {
                int* slot = fields[i] == "t_s"      ? &col_t
                            : fields[i] == "x_mm"   ? &col_x
                            : fields[i] == "y_mm"   ? &col_y
                            : fields[i] == "valid"  ? &col_valid
                            : fields[i] == "reason" ? &col_reason
                                                    : nullptr;
                if (!slot)
                    throw fail("unknown column '" + std::string(fields[i]) +
                               "' (expected t_s,x_mm,y_mm[,valid[,reason]])");
                if (*slot >= 0) throw fail("column '" + std::string(fields[i]) + "' appears twice");
                *slot = static_cast<int>(i);
            }
            if (col_t < 0 || col_x < 0 || col_y < 0) throw fail("header must name t_s, x_mm and y_mm");
            columns = fields.size();
            header_seen = true;
            continue;
        }
        if (fields.size() != columns)
            throw fail(std::to_string(fields.size()) + " fields, header has " + std::to_string(columns));
        auto number = [&](int col, const char* name) {
            std::string_view f = fields[static_cast<std::size_t>(col)];
            double v = 0;
            auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
            if (f.empty() || ec != std::errc() || end != f.data() + f.size())
                throw fail(std::string("column ") + name + ": '" + std::string(f) + "' is not a number");
            return v;
        };
        vision::PoseSample s;
        s.t_s = number(col_t, "t_s");
        s.valid = true;
        if (col_valid >= 0) {
            std::string_view f = fields[static_cast<std::size_t>(col_valid)];
            if (f == "1" || f == "true") s.valid = true;
            else if (f == "0" || f == "false") s.valid = false;
            else throw fail("column valid: '" + std::string(f) + "' must be 0 or 1");
        }
        // An invalid row may leave the position empty (gaitlab track writes it so).
        const bool no_position = !s.valid && fields[static_cast<std::size_t>(col_x)].empty() &&
                                 fields[static_cast<std::size_t>(col_y)].empty();
        if (!no_position) {
            s.x_mm = number(col_x, "x_mm");
            s.y_mm = number(col_y, "y_mm");
        }
        s.reason = s.valid ? vision::SampleReason::ok : vision::SampleReason::not_found;
        if (col_reason >= 0) {
            std::string_view f = fields[static_cast<std::size_t>(col_reason)];
            if (!f.empty() && !vision::parse_sample_reason(f, s.reason))
                throw fail("column reason: '" + std::string(f) +
                           "' (expected ok, not_found, occluded, rejected_static, ambiguous or camera_gap)");
        }
        if (!std::isfinite(s.t_s)) throw fail("column t_s: not finite");
        if (s.valid && (!std::isfinite(s.x_mm) || !std::isfinite(s.y_mm))) throw fail("position not finite");
        if (!track.empty() && s.t_s < track.back().t_s)
            throw fail("t_s " + plain_number(s.t_s) + " goes back in time (previous " + plain_number(track.back().t_s) +
                       ")");
        track.push_back(s);
    }
    if (!header_seen)
        throw std::runtime_error(source + ": empty file (expected header t_s,x_mm,y_mm[,valid[,reason]])");
    return track;
}

std::string format_track_csv(const Track& track) {
    std::string s = "t_s,x_mm,y_mm,valid,reason\n";
    for (const auto& p : track)
        s += plain_number(p.t_s, 10) + "," + plain_number(p.x_mm, 8) + "," + plain_number(p.y_mm, 8) + "," +
             (p.valid ? "1," + std::string("ok") : "0," + std::string(vision::to_string(p.reason))) + "\n";
    return s;
}

}  // namespace gl::trainer
