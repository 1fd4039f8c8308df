// Issue 14: the GIF's palette from a sample of frames, so that the encoder holds no frame and its memory does
// not grow with the number of frames; the GIF it makes is still every frame at the GIF's size, right to
// the palette's steps.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "render/animation/animation_encoders.hpp"
#include "video_probe.hpp"

namespace fs = std::filesystem;
using equibal::render::GifEncoder;

namespace {

// The process's resident memory now [bytes] (/proc/self/statm: pages).
double resident_bytes() {
    std::ifstream statm("/proc/self/statm");
    long long size = 0, resident = 0;
    statm >> size >> resident;
    return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE));
}

// A frame in one flat colour (every pixel changes from the frame before, so a held difference is the whole
// frame, while the GIF of it stays tiny), with a square at a place that moves.
void fill_frame(std::vector<std::uint32_t>& pixels, int width, int height, int k) {
    const std::uint32_t background = k % 2 == 0 ? 0xFFE69F00u : 0xFF0072B2u;
    std::fill(pixels.begin(), pixels.end(), background);
    const int x0 = (16 * k) % (width - 64), y0 = height / 4;
    for (int y = y0; y < y0 + 64; ++y)
        for (int x = x0; x < x0 + 64; ++x) pixels[static_cast<std::size_t>(y) * width + x] = 0xFF000000u;
}

// Resident memory growth while `frames` frames are added, and the GIF.
std::pair<double, std::string> encode(int frames, bool sampled) {
    const int width = 1280, height = 720;
    std::vector<std::uint32_t> pixels(static_cast<std::size_t>(width) * height);
    GifEncoder encoder(width, height, 24.0, 640);
    if (sampled)
        for (int k = 0; k < 4; ++k) {
            fill_frame(pixels, width, height, k);
            encoder.add_palette_sample({pixels.data(), width, height});
        }
    fill_frame(pixels, width, height, 0);
    encoder.add({pixels.data(), width, height});
    const double before = resident_bytes();
    for (int k = 1; k < frames; ++k) {
        fill_frame(pixels, width, height, k);
        encoder.add({pixels.data(), width, height});
    }
    const double growth = resident_bytes() - before;
    return {growth, encoder.finish()};
}

}  // namespace

TEST_CASE("a GIF with its palette from a sample holds no frame: its memory does not grow with the frames",
          "[animation][encoders][memory]") {
    constexpr int kFrames = 150;
    const auto [held_growth, held_gif] = encode(kFrames, false);
    const auto [sampled_growth, sampled_gif] = encode(kFrames, true);
    INFO("held: " << held_growth / 1e6 << " MB, sampled: " << sampled_growth / 1e6 << " MB");
    // The control: holding 149 whole-frame differences at 640 x 360 (0.92 MB each) shows.
    CHECK(held_growth > 100e6);
    CHECK(sampled_growth < 15e6);

    // The sampled GIF: every frame, the right colours where they must be.
    const fs::path path = fs::temp_directory_path() / fmt::format("equibal-test-gif-{}.gif", ::getpid());
    std::ofstream(path, std::ios::binary) << sampled_gif;
    const equibal::test::DecodedVideo video = equibal::test::decode_video(path);
    fs::remove(path);
    REQUIRE(video.frames.size() == static_cast<std::size_t>(kFrames));
    CHECK(video.width == 640);
    CHECK(video.height == 360);
    for (int k : {0, 1, 77, 149}) {
        INFO("frame " << k);
        const std::uint32_t background = video.pixel(static_cast<std::size_t>(k), 600, 300);
        const std::uint32_t expected = k % 2 == 0 ? 0xE69F00u : 0x0072B2u;
        for (int c = 0; c < 3; ++c)
            CHECK(static_cast<int>((background >> (8 * c)) & 0xFF) ==
                  Approx(static_cast<int>((expected >> (8 * c)) & 0xFF)).margin(10));
        const int x = ((16 * k) % (1280 - 64) + 32) / 2, y = (180 + 32) / 2;
        const std::uint32_t square = video.pixel(static_cast<std::size_t>(k), x, y);
        for (int c = 0; c < 3; ++c) CHECK(static_cast<int>((square >> (8 * c)) & 0xFF) <= 10);
    }
}
