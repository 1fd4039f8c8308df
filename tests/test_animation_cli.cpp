// equibal animate end to end: the default animation of the paper's case (72 frames of 1280 x 720, an MP4
// and a GIF of 72 frames each, read back by ffprobe), both backends giving the same frames, a backend that
// cannot start, bad options, progress and --quiet.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <png.h>

#include "gl_support.hpp"
#include "report_support.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using equibal::render::gl::Backend;
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

int count_lines(const std::string& text) {
    int n = 0;
    for (char c : text) n += c == '\n';
    return n;
}

struct Run {
    int exit_code;
    std::string out, err;
};

// A fresh working folder per test, removed afterwards.
class Sandbox {
public:
    Sandbox() {
        std::random_device device;
        root_ = fs::temp_directory_path() / fmt::format("equibal-test-animate-{:08x}{:08x}", device(), device());
        fs::create_directories(work());
    }
    ~Sandbox() {
        std::error_code ignored;
        fs::remove_all(root_, ignored);
    }
    Sandbox(const Sandbox&) = delete;
    Sandbox& operator=(const Sandbox&) = delete;

    fs::path work() const { return root_ / "work"; }
    fs::path path(const std::string& relative) const { return work() / relative; }

    // `environment` is prefixed to the command (e.g. "LIBGL_DRIVERS_PATH=/nowhere").
    Run run(const std::string& arguments, const std::string& environment = "") const {
        const fs::path out = root_ / "stdout.txt", err = root_ / "stderr.txt";
        const std::string command = fmt::format("cd '{}' && {} '{}' {} > '{}' 2> '{}'", work().string(), environment,
                                                EQUIBAL_EXECUTABLE, arguments, out.string(), err.string());
        const int status = std::system(command.c_str());
        const int code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + status;
        return {code, read_text(out), read_text(err)};
    }

    // ffprobe's answer for one stream entry, e.g. "nb_read_frames".
    std::string probe(const std::string& file, const std::string& entries) const {
        const fs::path out = root_ / "probe.txt";
        const std::string command =
            fmt::format("ffprobe -v error -count_frames -select_streams v:0 -show_entries {} -of default=nw=1 '{}' > '{}'",
                        entries, path(file).string(), out.string());
        REQUIRE(std::system(command.c_str()) == 0);
        return read_text(out);
    }

private:
    fs::path root_;
};

struct PngSize {
    unsigned width = 0, height = 0;
};
PngSize png_size(const std::string& bytes) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()) == 0) return {};
    png_image_free(&image);
    return {image.width, image.height};
}

// A short, small animation: quick to run, enough to compare backends and options.
const char* const kSmall = "--frames 4 --resolution 320x180 --gif-width 160";

}  // namespace

TEST_CASE("animate writes 72 different 1280x720 frames, a 3 s MP4 and a GIF of 72 frames each", "[cli][animation]") {
    EQUIBAL_REQUIRE_GL(Backend::egl);  // the default, auto, starts EGL where it can
    if (!equibal::test::on_path("ffprobe")) EQUIBAL_SKIP("ffprobe is not installed (bash .ci/install installs ffmpeg)");
    const Sandbox box;
    const Run run = box.run("animate");
    REQUIRE(run.exit_code == 0);
    CHECK_THAT(run.out, Contains("rendering with EGL"));
    // Not a terminal: a few plain progress lines, the last with every frame.
    CHECK_THAT(run.err, Contains("72/72 frames rendered, 72 encoded"));
    CHECK(count_lines(run.err) <= 6);

    std::set<std::string> frames;
    for (int k = 0; k < 72; ++k) {
        const fs::path file = box.path(fmt::format("output/paper/frames/frame_{:04d}.png", k));
        REQUIRE(fs::exists(file));
        const std::string bytes = read_text(file);
        const PngSize size = png_size(bytes);
        CHECK(size.width == 1280u);
        CHECK(size.height == 720u);
        frames.insert(bytes);
    }
    CHECK(frames.size() == 72u);  // no two alike
    CHECK_FALSE(fs::exists(box.path("output/paper/frames/frame_0072.png")));

    const std::string mp4 = box.probe("output/paper/animation.mp4",
                                      "stream=codec_name,pix_fmt,width,height,nb_read_frames,duration,color_space,"
                                      "color_primaries,color_transfer,color_range");
    CHECK_THAT(mp4, Contains("codec_name=h264"));
    CHECK_THAT(mp4, Contains("pix_fmt=yuv420p"));
    CHECK_THAT(mp4, Contains("width=1280\nheight=720"));
    CHECK_THAT(mp4, Contains("nb_read_frames=72"));
    CHECK_THAT(mp4, Contains("duration=3.000000"));
    CHECK_THAT(mp4, Contains("color_space=bt709"));
    CHECK_THAT(mp4, Contains("color_primaries=bt709"));
    CHECK_THAT(mp4, Contains("color_transfer=bt709"));
    CHECK_THAT(mp4, Contains("color_range=tv"));
    const std::string gif = box.probe("output/paper/animation.gif", "stream=codec_name,width,height,nb_read_frames,duration");
    CHECK_THAT(gif, Contains("codec_name=gif"));
    CHECK_THAT(gif, Contains("width=640\nheight=360"));
    CHECK_THAT(gif, Contains("nb_read_frames=72"));
    CHECK_THAT(gif, Contains("duration=3.000000"));
}

TEST_CASE("animate: EGL and OSMesa give the same frames", "[cli][animation]") {
    EQUIBAL_REQUIRE_GL(Backend::egl);
    EQUIBAL_REQUIRE_GL(Backend::osmesa);
    const Sandbox box;
    const Run egl = box.run(fmt::format("animate {} --gl egl --out egl -q", kSmall));
    const Run osmesa = box.run(fmt::format("animate {} --gl osmesa --out osmesa -q", kSmall));
    REQUIRE(egl.exit_code == 0);
    REQUIRE(osmesa.exit_code == 0);
    CHECK_THAT(egl.out, Contains("rendering with EGL"));
    CHECK_THAT(osmesa.out, Contains("rendering with OSMesa"));
    for (int k = 0; k < 4; ++k) {
        const std::string name = fmt::format("frames/frame_{:04d}.png", k);
        INFO(name);
        CHECK(read_text(box.path("egl/" + name)) == read_text(box.path("osmesa/" + name)));
    }
}

TEST_CASE("animate: a backend that cannot start is one line and exit 1, and auto then uses the other", "[cli][animation]") {
    EQUIBAL_REQUIRE_GL(Backend::osmesa);  // what auto falls back to
    const Sandbox box;
    // Mesa's EGL without its driver (what libegl-mesa0 without libgl1-mesa-dri looks like): OSMesa keeps its
    // own copy of llvmpipe, so only EGL fails.
    const std::string no_driver = "LIBGL_DRIVERS_PATH=/nonexistent";
    const Run egl = box.run(fmt::format("animate {} --gl egl", kSmall), no_driver);
    CHECK(egl.exit_code == 1);
    CHECK_THAT(egl.err, StartsWith("equibal: error: --gl egl: EGL: "));
    CHECK(count_lines(egl.err) == 1);
    CHECK_FALSE(fs::exists(box.path("output")));

    const Run fallback = box.run(fmt::format("animate {} -q", kSmall), no_driver);
    REQUIRE(fallback.exit_code == 0);
    CHECK_THAT(fallback.out, Contains("could not start EGL: "));
    CHECK_THAT(fallback.out, Contains("rendering with OSMesa"));
    CHECK(fs::exists(box.path("output/paper/animation.mp4")));
}

TEST_CASE("animate: bad options are one line naming the option, exit 2, nothing written", "[cli][animation]") {
    const Sandbox box;
    for (const char* bad : {"--frames 1", "--frames 100000", "--resolution 1280", "--resolution 1281x720",
                            "--resolution 32x32", "--fps 0", "--gif-width 2000", "--gl glx", "--nu 2"}) {
        INFO(bad);
        const Run run = box.run(fmt::format("animate {}", bad));
        CHECK(run.exit_code == 2);
        CHECK_THAT(run.err, StartsWith("equibal: error: "));
        CHECK(count_lines(run.err) == 1);
        const std::string option = std::string(bad).substr(0, std::string(bad).find(' '));
        CHECK_THAT(run.err, Contains(option.substr(2)));
    }
    CHECK_FALSE(fs::exists(box.path("output")));
}

TEST_CASE("animate: --quiet prints no progress, and a shorter run leaves no frames of a longer one", "[cli][animation]") {
    EQUIBAL_REQUIRE_GL(Backend::automatic);
    const Sandbox box;
    REQUIRE(box.run("animate --frames 6 --resolution 320x180 --gif-width 160 -q").exit_code == 0);
    CHECK(fs::exists(box.path("output/paper/frames/frame_0005.png")));
    const Run run = box.run(fmt::format("animate {} -q", kSmall));
    REQUIRE(run.exit_code == 0);
    CHECK(run.err.empty());
    CHECK(fs::exists(box.path("output/paper/frames/frame_0003.png")));
    CHECK_FALSE(fs::exists(box.path("output/paper/frames/frame_0004.png")));
    CHECK_FALSE(fs::exists(box.path("output/paper/frames/frame_0005.png")));
}
