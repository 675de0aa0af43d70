// Numbers for humans and CSV files: plain decimal notation (never 1e-05), up to `significant`
// significant digits, trailing zeros trimmed: 790, 0.58, 0.000123457.
#pragma once
#include <string>

namespace gl::trainer {

std::string plain_number(double x, int significant = 6);

}  // namespace gl::trainer
