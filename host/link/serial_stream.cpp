#include "link/serial_stream.h"

#include <stdexcept>

namespace gl::link {

void open_serial(boost::asio::serial_port& port, const std::string& path, unsigned baud) {
    boost::system::error_code ec;
    port.open(path, ec);
    if (ec) throw std::runtime_error("cannot open serial port " + path + ": " + ec.message());
    using sp = boost::asio::serial_port_base;
    port.set_option(sp::baud_rate(baud), ec);
    if (!ec) port.set_option(sp::character_size(8), ec);
    if (!ec) port.set_option(sp::parity(sp::parity::none), ec);
    if (!ec) port.set_option(sp::stop_bits(sp::stop_bits::one), ec);
    if (!ec) port.set_option(sp::flow_control(sp::flow_control::none), ec);
    if (ec) {
        boost::system::error_code ignored;
        port.close(ignored);
        throw std::runtime_error("cannot configure serial port " + path + ": " + ec.message());
    }
}

}  // namespace gl::link
