#include "exporters/png_encoder.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "scene/error.h"

namespace berrysynth::exporters {
namespace {

void PutU32(std::string& out, uint32_t v) {
    const char bytes[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
    out.append(bytes, 4);
}

void PutChunk(std::string& out, const char type[4], const char* data, size_t size) {
    PutU32(out, static_cast<uint32_t>(size));
    const size_t start = out.size();
    out.append(type, 4);
    out.append(data, size);
    PutU32(out, static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(out.data() + start), static_cast<uInt>(out.size() - start))));
}

// One row in PNG byte order (RGB, big-endian 16-bit) with the Sub filter: each byte minus the
// byte one pixel to its left.
void FilterRow(const cv::Mat& image, int y, int bytes_per_pixel, unsigned char* out) {
    const int n = image.cols * bytes_per_pixel;
    out[0] = 1;  // filter type Sub
    unsigned char* row = out + 1;
    if (image.type() == CV_8UC3) {
        const unsigned char* in = image.ptr<unsigned char>(y);
        for (int x = 0; x < image.cols; ++x) {
            row[3 * x] = in[3 * x + 2], row[3 * x + 1] = in[3 * x + 1], row[3 * x + 2] = in[3 * x];
        }
    } else if (image.type() == CV_16UC1) {
        const uint16_t* in = image.ptr<uint16_t>(y);
        for (int x = 0; x < image.cols; ++x) row[2 * x] = static_cast<unsigned char>(in[x] >> 8), row[2 * x + 1] = static_cast<unsigned char>(in[x]);
    } else {
        std::memcpy(row, image.ptr<unsigned char>(y), static_cast<size_t>(n));
    }
    for (int i = n - 1; i >= bytes_per_pixel; --i) row[i] = static_cast<unsigned char>(row[i] - row[i - bytes_per_pixel]);
}

// zlib's state, the filtered row and the compressed bytes, kept per thread and reused: a frame's
// three images otherwise allocated about 3 MB and freed it again, every frame.
struct Deflater {
    z_stream z{};
    std::vector<unsigned char> row;
    std::string idat;
    Deflater() {
        if (deflateInit2(&z, 1, Z_DEFLATED, 15, 8, Z_RLE) != Z_OK) ThrowIo("zlib: cannot start deflate");
    }
    ~Deflater() { deflateEnd(&z); }
    Deflater(const Deflater&) = delete;
    Deflater& operator=(const Deflater&) = delete;
};

}  // namespace

std::string EncodePng(const cv::Mat& image) {
    BERRYSYNTH_CHECK(image.type() == CV_8UC1 || image.type() == CV_8UC3 || image.type() == CV_16UC1);
    const int bytes_per_pixel = static_cast<int>(image.elemSize());
    const int bit_depth = image.depth() == CV_16U ? 16 : 8;
    const int color_type = image.channels() == 3 ? 2 : 0;  // truecolour or greyscale

    std::string header;
    PutU32(header, static_cast<uint32_t>(image.cols));
    PutU32(header, static_cast<uint32_t>(image.rows));
    header += {static_cast<char>(bit_depth), static_cast<char>(color_type), 0, 0, 0};

    thread_local Deflater d;
    z_stream& z = d.z;
    if (deflateReset(&z) != Z_OK) ThrowIo("zlib: cannot restart deflate");
    const size_t row_bytes = static_cast<size_t>(image.cols) * bytes_per_pixel + 1;
    d.idat.resize(std::max<size_t>(d.idat.size(), deflateBound(&z, static_cast<uLong>(row_bytes * image.rows))));
    d.row.resize(row_bytes);
    z.next_out = reinterpret_cast<Bytef*>(d.idat.data());
    z.avail_out = static_cast<uInt>(d.idat.size());
    for (int y = 0; y < image.rows; ++y) {
        FilterRow(image, y, bytes_per_pixel, d.row.data());
        z.next_in = d.row.data();
        z.avail_in = static_cast<uInt>(row_bytes);
        if (deflate(&z, y + 1 == image.rows ? Z_FINISH : Z_NO_FLUSH) == Z_STREAM_ERROR) ThrowIo("zlib: deflate failed");
    }

    std::string png("\x89PNG\r\n\x1a\n", 8);
    png.reserve(8 + 3 * 12 + header.size() + z.total_out);
    PutChunk(png, "IHDR", header.data(), header.size());
    PutChunk(png, "IDAT", d.idat.data(), z.total_out);
    PutChunk(png, "IEND", "", 0);
    return png;
}

}  // namespace berrysynth::exporters
