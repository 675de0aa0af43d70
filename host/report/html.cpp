#include "report/html.h"
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include "config/gene_layout.h"
#include "trainer/plain_number.h"

namespace gl::report {

std::string html_escape(const std::string& s) {
    std::string o;
    o.reserve(s.size());
    for (char c : s) {
        switch (c) {
        case '&': o += "&amp;"; break;
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '"': o += "&quot;"; break;
        default: o += c;
        }
    }
    return o;
}

std::string num(double x, int significant) { return trainer::plain_number(x, significant); }

std::string html_table(const std::string& id, const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
    std::string o = "<table id=\"" + id + "\">\n<thead><tr>";
    for (const auto& h : header) o += "<th>" + h + "</th>";
    o += "</tr></thead>\n<tbody>\n";
    for (const auto& r : rows) {
        o += "<tr>";
        for (const auto& c : r) o += "<td>" + c + "</td>";
        o += "</tr>\n";
    }
    return o + "</tbody>\n</table>\n";
}

std::vector<std::string> gene_names() {
    std::vector<std::string> out;
    out.reserve(std::size(config::kGeneNames));
    for (auto n : config::kGeneNames) out.emplace_back(n);
    return out;
}
std::vector<std::string> gene_cells(const trainer::Genes& g) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < config::kGeneCount; ++i) out.push_back(num(g[i], 4));
    return out;
}

std::string html_page(const std::string& title, const std::string& body) {
    return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(title) +
           "</title>\n<style>\n"
           "body{font-family:sans-serif;margin:1.5em auto;max-width:1100px;padding:0 1em;color:#222}\n"
           "h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:2em}\n"
           "table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}\n"
           "th,td{border:1px solid #ccc;padding:2px 6px;text-align:right}th{background:#f0f0f0}\n"
           "td:first-child,th:first-child{text-align:left}\n"
           "pre{background:#f7f7f7;border:1px solid #ddd;padding:0.6em;font-size:0.85em;overflow:auto}\n"
           "figure.plot{margin:1em 0}figure.plot svg{width:100%;height:auto;max-width:900px}\n"
           "figcaption{font-size:0.85em;color:#555}.note{color:#666;font-size:0.9em}\n"
           "</style>\n</head>\n<body>\n" +
           body + "</body>\n</html>\n";
}

std::string html_figure(const std::string& id, const std::string& svg, const std::string& caption) {
    return "<figure class=\"plot\" id=\"" + id + "\">\n" + svg + "\n<figcaption>" + caption +
           "</figcaption>\n</figure>\n";
}

void write_text_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write");
}

void write_file_atomic(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    write_text_file(tmp, text);
    std::filesystem::rename(tmp, path);
}

std::string now_text() {
    std::time_t t = std::time(nullptr);
    std::tm tm{};
    localtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
    return buf;
}

}  // namespace gl::report
