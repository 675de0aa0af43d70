// Opening a serial port or pseudo-terminal with Boost.Asio.
// (libserialport cannot open a Linux pty: its sp_open issues TIOCMGET, which ptys reject;
// Asio's serial_port works on both, so all port I/O goes through Asio.)
#pragma once
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange without it under C++20
#include <boost/asio/serial_port.hpp>
#include <string>

namespace gl::link {

// Opens path at baud, raw 8N1, no flow control. Throws std::runtime_error naming the path.
void open_serial(boost::asio::serial_port& port, const std::string& path, unsigned baud);

}  // namespace gl::link
