#pragma once
// An animation of a solved problem, rendered and encoded in one pass: frames go to the encoders as they are
// rendered, instead of all frames being held in memory. The calling thread renders (it holds the GL
// context); one thread per encoder (PNG frames, MP4, GIF) encodes, so that on two cores rendering and
// encoding overlap. A small pool of frame buffers bounds the memory: the renderer waits for a buffer that
// every encoder has finished with.
//
// The result is bytes; the caller writes them (io::write_files), so a failure anywhere writes nothing.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "animation_frame.hpp"

namespace equibal::render {

struct EncoderSettings {
    double fps = 24.0;
    int gif_width = 640;  // [px]; the height keeps the frame's aspect ratio
    bool png_frames = true, mp4 = true, gif = true;
    int png_level = 1;    // zlib level of the PNG frames
    int buffers = 4;      // frames in flight between the renderer and the encoders (3.7 MB each at 720p)
    // The GIF's palette from this many frames evenly spaced over the turn, rendered first (all frames if
    // fewer), so that the GIF holds no frame (GifEncoder::add_palette_sample); 0: from every frame, held.
    int gif_palette_sample = 16;
    // Where each frame's PNG goes as soon as it is encoded (on the PNG encoder's thread, frame by frame in
    // order): e.g. into the output transaction's staging folder, so that the frames are not all held in
    // memory. Unset: they are returned in AnimationFiles::frames.
    std::function<void(int frame, std::string png)> png_sink;
};

struct AnimationFiles {
    std::vector<std::string> frames;  // PNG bytes of frame k at index k (empty without png_frames)
    std::string mp4, gif;             // empty when not asked for
};

// Where the run is: frames rendered, frames every encoder has taken, of `total`; `finishing` once every
// frame is encoded and the encoders write their files (the GIF's palette is applied then).
struct Progress {
    int rendered = 0, encoded = 0, total = 0;
    bool finishing = false;
};
using ProgressCallback = std::function<void(const Progress&)>;

// Renders every frame of `renderer` and encodes them as `settings` asks. The progress callback runs on the
// calling thread. An encoder's failure stops the rendering and is rethrown here.
AnimationFiles render_animation(FrameRenderer& renderer, const EncoderSettings& settings,
                                const ProgressCallback& progress = {});

// The frames' file names inside the output folder: "frames/frame_0000.png", ...
std::string frame_file_name(int frame);
// Whether a file name inside frames/ is one frame_file_name() gives ("frame_0042.png"): the files an earlier
// animation left there that a shorter one must remove (in its commit, io::StaleFiles).
bool is_frame_file_name(std::string_view file_name);
inline constexpr const char* kFramesFolder = "frames";
inline constexpr const char* kMp4FileName = "animation.mp4";
inline constexpr const char* kGifFileName = "animation.gif";

}  // namespace equibal::render
