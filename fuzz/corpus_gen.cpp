// Writes seed inputs for the fuzz corpora: for every message of the protocol, its encoded wire
// form (<dir>/NN_<type>.wire) and its raw frame type+seq+payload (<dir>/NN_<type>.raw), the two
// ways fuzz_frame_parser reads its input.
#include <cstdio>
#include <string>

#include "protocol/frame.h"
#include "sample_messages.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s <output directory>\n", argv[0]);
        return 2;
    }
    const std::string dir = argv[1];
    int n = 0;
    for (const gl::proto::Frame& f : gl::proto::samples::all_frames()) {
        uint8_t wire[gl::proto::kMaxEncodedFrame];
        const size_t len = gl::proto::encode_frame(f, wire, sizeof wire);
        if (len == 0) {
            std::fprintf(stderr, "corpus_gen: cannot encode sample %d (type 0x%02x)\n", n, f.type);
            return 1;
        }
        char name[64];
        std::snprintf(name, sizeof name, "/%02d_%s", n++, gl::proto::type_name(f.type));
        const std::string base = dir + name;
        std::FILE* w = std::fopen((base + ".wire").c_str(), "wb");
        std::FILE* r = std::fopen((base + ".raw").c_str(), "wb");
        if (!w || !r) {
            std::fprintf(stderr, "corpus_gen: cannot write %s.*\n", base.c_str());
            return 1;
        }
        std::fwrite(wire, 1, len, w);
        const uint8_t head[2] = {f.type, f.seq};
        std::fwrite(head, 1, 2, r);
        std::fwrite(f.payload, 1, f.len, r);
        std::fclose(w);
        std::fclose(r);
    }
    std::printf("corpus_gen: %d messages written to %s\n", n, dir.c_str());
    return 0;
}
