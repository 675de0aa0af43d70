// Small helpers shared by the HTML pages (report.html, comparison.html).
#pragma once
#include <string>
#include <vector>
#include "trainer/genes.h"

namespace gl::report {

std::string html_escape(const std::string& s);
std::string num(double x, int significant = 6);  // plain notation (trainer::plain_number)
// <table id=..><tr><th>..</th>..</tr> ... ; cells are already HTML.
std::string html_table(const std::string& id, const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows);
// "<th>" names of the 12 genes in order (T_ms, phi1, ..., L_mm).
std::vector<std::string> gene_names();
std::vector<std::string> gene_cells(const trainer::Genes& g);
// Page frame: <!DOCTYPE html> .. <style> (inline, no external resources) .. body.
std::string html_page(const std::string& title, const std::string& body);
// <figure class="plot" id=..>SVG<figcaption>..</figcaption></figure>
std::string html_figure(const std::string& id, const std::string& svg, const std::string& caption);
// Writes through a temporary file and a rename (a crash never leaves half a file).
void write_file_atomic(const std::string& path, const std::string& text);
void write_text_file(const std::string& path, const std::string& text);
// Current local time "2024-05-01 14:03:22".
std::string now_text();

}  // namespace gl::report
