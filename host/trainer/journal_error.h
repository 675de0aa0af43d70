// Any failure to read or write the trial journal, naming the database file.
#pragma once
#include <stdexcept>

namespace gl::trainer {

class JournalError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace gl::trainer
