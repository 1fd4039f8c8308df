// The encoders, read back by an independent decoder: PNG pixels exactly, the MP4's frames, duration and
// BT.709 tags, the GIF's frames, delays and loop.
#include <algorithm>
#include <array>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <iterator>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <png.h>

#include "render/animation/animation_encoders.hpp"
#include "report_support.hpp"
#include "support.hpp"
#include "video_probe.hpp"

using namespace equibal::render;
namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t argb(int r, int g, int b) {
    return 0xFF000000u | (static_cast<std::uint32_t>(r) << 16) | (static_cast<std::uint32_t>(g) << 8) |
           static_cast<std::uint32_t>(b);
}
int red(std::uint32_t p) { return static_cast<int>((p >> 16) & 0xFF); }
int green(std::uint32_t p) { return static_cast<int>((p >> 8) & 0xFF); }
int blue(std::uint32_t p) { return static_cast<int>(p & 0xFF); }

constexpr std::uint32_t kBackground = argb(255, 255, 255);
constexpr std::uint32_t kSquare = argb(213, 94, 0);  // Okabe-Ito vermillion: saturated, so the matrix shows

// Frame k: a 32 px square moving right by 8 px a frame on white, and a 16 px blue bar at the top left
// (asymmetric, so a flipped or mirrored image shows).
std::vector<std::uint32_t> synthetic_frame(int width, int height, int k) {
    std::vector<std::uint32_t> pixels(static_cast<std::size_t>(width * height), kBackground);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            auto& p = pixels[static_cast<std::size_t>(y * width + x)];
            if (x >= 16 + 8 * k && x < 48 + 8 * k && y >= 64 && y < 96) p = kSquare;
            if (x < 64 && y < 16) p = argb(0, 114, 178);
        }
    return pixels;
}

fs::path temporary_file(const std::string& name, const std::string& bytes) {
    const fs::path path = fs::temp_directory_path() / ("equibal-test-" + std::to_string(std::random_device{}()) + name);
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

}  // namespace

TEST_CASE("a PNG frame decodes to the same pixels, top row first", "[animation][encoders]") {
    const int width = 100, height = 120;
    std::vector<std::uint32_t> pixels = synthetic_frame(width, height, 3);
    std::mt19937 random(7);
    for (int k = 0; k < 500; ++k) pixels[random() % pixels.size()] = 0xFF000000u | (random() & 0xFFFFFFu);
    const std::string bytes = encode_png({pixels.data(), width, height});
    // An sRGB chunk (type "sRGB", one byte of intent) between the header and the data.
    const std::size_t srgb = bytes.find("sRGB");
    CHECK(srgb != std::string::npos);
    CHECK(srgb < bytes.find("IDAT"));

    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()) != 0);
    CHECK(image.width == 100u);
    CHECK(image.height == 120u);
    CHECK((image.format & PNG_FORMAT_FLAG_ALPHA) == 0);  // RGB: the frames are opaque
    image.format = PNG_FORMAT_BGRA;
    std::vector<std::uint32_t> decoded(pixels.size());
    REQUIRE(png_image_finish_read(&image, nullptr, decoded.data(), 0, nullptr) != 0);
    CHECK(decoded == pixels);
    CHECK(decoded[5] == argb(0, 114, 178));  // the bar is at the top
}

TEST_CASE("the MP4 has every frame, lasts frames / fps, is BT.709 yuv420p H.264, and shows the frames",
          "[animation][encoders]") {
    const int width = 320, height = 180, frames = 30;
    const double fps = 24.0;
    Mp4Encoder encoder(width, height, fps);
    for (int k = 0; k < frames; ++k) {
        const auto pixels = synthetic_frame(width, height, k);
        encoder.add({pixels.data(), width, height});
    }
    const fs::path path = temporary_file(".mp4", encoder.finish());
    const equibal::test::DecodedVideo video = equibal::test::decode_video(path);
    fs::remove(path);

    CHECK(video.codec == "h264");
    CHECK(video.width == width);
    CHECK(video.height == height);
    CHECK(video.pixel_format == AV_PIX_FMT_YUV420P);
    CHECK(video.primaries == AVCOL_PRI_BT709);
    CHECK(video.transfer == AVCOL_TRC_BT709);
    CHECK(video.matrix == AVCOL_SPC_BT709);
    CHECK(video.range == AVCOL_RANGE_MPEG);
    REQUIRE(video.frames.size() == static_cast<std::size_t>(frames));
    CHECK(video.duration == Approx(frames / fps).margin(1e-3));
    for (double d : video.packet_durations) CHECK(d == Approx(1 / fps).margin(1e-4));

    // Decoded with the declared matrix, the square has its colour (4:2:0 and CRF 20 leave a few levels) and
    // is where frame k put it; the bar stays at the top.
    for (int k : {0, 13, 29}) {
        const std::uint32_t p = video.pixel(static_cast<std::size_t>(k), 32 + 8 * k, 80);
        CHECK(red(p) == Approx(213).margin(8));
        CHECK(green(p) == Approx(94).margin(8));
        CHECK(blue(p) == Approx(0).margin(8));
        CHECK(red(video.pixel(static_cast<std::size_t>(k), 32 + 8 * k, 120)) > 245);
        CHECK(blue(video.pixel(static_cast<std::size_t>(k), 20, 6)) == Approx(178).margin(8));
    }
}

TEST_CASE("the GIF loops, has every frame at the GIF width, and its delays add up to frames / fps",
          "[animation][encoders]") {
    const int width = 320, height = 180, frames = 30;
    const double fps = 24.0;
    GifEncoder encoder(width, height, fps, 160);
    for (int k = 0; k < frames; ++k) {
        const auto pixels = synthetic_frame(width, height, k);
        encoder.add({pixels.data(), width, height});
    }
    const std::string bytes = encoder.finish();
    CHECK(bytes.substr(0, 6) == "GIF89a");
    // The NETSCAPE2.0 application extension with a loop count of 0: loop for ever.
    const std::string loop_for_ever = std::string("NETSCAPE2.0\x03\x01\x00\x00", 15);
    CHECK(bytes.find(loop_for_ever) != std::string::npos);

    const fs::path path = temporary_file(".gif", bytes);
    const equibal::test::DecodedVideo video = equibal::test::decode_video(path);
    fs::remove(path);
    CHECK(video.codec == "gif");
    CHECK(video.width == 160);
    CHECK(video.height == 90);
    REQUIRE(video.frames.size() == static_cast<std::size_t>(frames));
    CHECK(video.duration == Approx(frames / fps).margin(0.011));
    for (double d : video.packet_durations) CHECK((d == Approx(0.04).margin(1e-6) || d == Approx(0.05).margin(1e-6)));
    for (int k : {0, 17, 29}) {
        const std::uint32_t p = video.pixel(static_cast<std::size_t>(k), (32 + 8 * k) / 2, 40);
        CHECK(red(p) == Approx(213).margin(12));
        CHECK(green(p) == Approx(94).margin(12));
        CHECK(blue(p) == Approx(0).margin(12));
    }
    // Every pixel of every frame: the frame halved by averaging 2 x 2 pixels, within the palette's steps.
    // (The encoder keeps the frames as differences from the one before until the palette exists: a wrong
    // difference shows here.)
    for (int k = 0; k < frames; ++k) {
        const auto full = synthetic_frame(width, height, k);
        double total = 0.0;
        int worst = 0;
        for (int y = 0; y < 90; ++y)
            for (int x = 0; x < 160; ++x)
                for (int shift : {0, 8, 16}) {
                    int sum = 0;
                    for (int dy = 0; dy < 2; ++dy)
                        for (int dx = 0; dx < 2; ++dx)
                            sum += static_cast<int>((full[static_cast<std::size_t>((2 * y + dy) * width + 2 * x + dx)] >> shift) & 0xFF);
                    const int expected = (sum + 2) / 4;
                    const int got = static_cast<int>((video.pixel(static_cast<std::size_t>(k), x, y) >> shift) & 0xFF);
                    total += std::abs(got - expected);
                    worst = std::max(worst, std::abs(got - expected));
                }
        INFO("frame " << k);
        CHECK(total / (160 * 90 * 3) < 1.0);
        CHECK(worst < 24);
    }
}

TEST_CASE("the MP4 is faststart: its index (moov) before its data (mdat), as ffprobe reads the atoms",
          "[animation][encoders]") {
    const int width = 160, height = 96;
    Mp4Encoder encoder(width, height, 24.0);
    for (int k = 0; k < 12; ++k) {
        const auto pixels = synthetic_frame(width, height, k);
        encoder.add({pixels.data(), width, height});
    }
    const std::string bytes = encoder.finish();
    // The top-level boxes, read here: size (32-bit big-endian) and type.
    std::vector<std::string> boxes;
    for (std::size_t at = 0; at + 8 <= bytes.size();) {
        const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + i])); };
        const std::uint32_t size = byte(0) << 24 | byte(1) << 16 | byte(2) << 8 | byte(3);
        boxes.push_back(bytes.substr(at + 4, 4));
        if (size < 8) break;
        at += size;
    }
    const auto moov = std::find(boxes.begin(), boxes.end(), "moov"), mdat = std::find(boxes.begin(), boxes.end(), "mdat");
    REQUIRE(moov != boxes.end());
    REQUIRE(mdat != boxes.end());
    CHECK(moov < mdat);
    CHECK(boxes.front() == "ftyp");
    // ffprobe's own trace names the top-level atoms in the order it meets them.
    if (!equibal::test::on_path("ffprobe")) EQUIBAL_SKIP("ffprobe is not installed (bash .ci/install installs ffmpeg)");
    const fs::path path = temporary_file(".mp4", bytes);
    const std::string trace = path.string() + ".trace";
    const std::string command = "ffprobe -v trace '" + path.string() + "' > /dev/null 2> '" + trace + "'";
    REQUIRE(std::system(command.c_str()) == 0);
    std::ifstream in(trace);
    const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t moov_at = log.find("type:'moov' parent:'root'"), mdat_at = log.find("type:'mdat' parent:'root'");
    REQUIRE(moov_at != std::string::npos);
    REQUIRE(mdat_at != std::string::npos);
    CHECK(moov_at < mdat_at);
    // And it still decodes, every frame.
    CHECK(equibal::test::decode_video(path).frames.size() == 12u);
    fs::remove(path);
    fs::remove(trace);
}
