#pragma once
// The animation's encoders, each fed one frame at a time and giving its file's bytes at the end (the caller
// writes them through the project's all-or-nothing writer, io::write_files). All in-process: libpng for
// the frames, libavcodec + libx264 for the MP4, libavfilter + libavcodec for the GIF; never an external
// program.
//
// A frame is Cairo's CAIRO_FORMAT_ARGB32 image: width * height native-endian 0xAARRGGBB words, top row
// first, opaque (FFmpeg's AV_PIX_FMT_RGB32 is the same layout).
#include <cstdint>
#include <memory>
#include <string>

namespace equibal::render {

struct FrameView {
    const std::uint32_t* pixels;
    int width, height;
};

// One PNG (8-bit RGB, the alpha channel dropped since frames are opaque). zlib level 1: the frames are
// flat colour and line art, which level 1 already packs well; higher levels cost several times the time
// for a few percent.
std::string encode_png(FrameView frame, int zlib_level = 1);

// H.264 (libx264, yuv420p) in an MP4, tagged BT.709 (primaries, transfer and matrix, limited
// range) so that browsers and slide software show the colours the frames have. Width and height must be
// even (4:2:0 chroma). Each packet carries its duration: FFmpeg 5.1 leaves it 0 otherwise and the file
// comes out a frame short in time.
class Mp4Encoder {
public:
    Mp4Encoder(int width, int height, double fps);
    ~Mp4Encoder();
    Mp4Encoder(const Mp4Encoder&) = delete;
    Mp4Encoder& operator=(const Mp4Encoder&) = delete;

    void add(FrameView frame);
    // Flushes the encoder, writes the trailer and gives the file. Call once; the encoder is done after.
    std::string finish();

private:
    struct State;
    std::unique_ptr<State> state_;
};

// A looping GIF `gif_width` pixels wide (height to keep the aspect), one palette for the whole animation
// from libavfilter's palettegen (stats_mode=diff: colours of what moves, about half the cost of full
// statistics) applied with paletteuse. palettegen gives its palette only at the end of the stream, so
// paletteuse keeps the scaled frames until then (72 frames at 640 x 360: about 66 MB, not 265 MB at 720p).
// Frame delays are whole centiseconds (the GIF's unit) that add up to frames / fps; above 50 fps, frames that
// would start less than 2 cs after the one shown before are left out (browsers show shorter delays as 10 cs).
class GifEncoder {
public:
    GifEncoder(int width, int height, double fps, int gif_width);
    ~GifEncoder();
    GifEncoder(const GifEncoder&) = delete;
    GifEncoder& operator=(const GifEncoder&) = delete;

    // Optional, before the first add(): frames (a sample of the animation, e.g. evenly spaced over the turn)
    // that alone make the palette. Then add() maps and encodes each frame as it comes and nothing is held,
    // so the memory does not grow with the number of frames (issue 14: 3600 frames at 7680 px wide held
    // gigabytes). Without a sample, the palette is made from every frame, which are held until finish().
    void add_palette_sample(FrameView frame);
    void add(FrameView frame);
    std::string finish();

private:
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace equibal::render
