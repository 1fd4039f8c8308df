#include "animation_encoders.hpp"

#include <algorithm>
#include <new>
#include <cmath>
#include <condition_variable>
#include <csetjmp>
#include <cstring>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <png.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace equibal::render {
namespace {

// ---------------------------------------------------------------------------------------------------------
// PNG

struct PngWrite {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~PngWrite() { png_destroy_write_struct(&png, &info); }
};

void append_to_string(png_structp png, png_bytep data, png_size_t length) {
    static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}

// libpng reports errors by longjmp to here: only trivially destructible locals live in this frame. Each row
// goes to libpng as R, G, B bytes packed here from the 0xAARRGGBB words (whatever the byte order): a tight
// loop that costs a fraction of libpng's own swap-and-strip transformations.
bool write_png_rows(png_structp png, png_infop info, FrameView frame, png_bytep row, int level) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_IHDR(png, info, static_cast<png_uint_32>(frame.width), static_cast<png_uint_32>(frame.height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);  // the frames' colours are sRGB
    png_set_compression_level(png, level);
    // No row filter: on flat colour and line art deflate alone packs as well as the "up" filter (99 kB
    // against 114 kB for a 1280 x 720 frame) in two thirds of the time, and libpng's adaptive choice
    // among five filters costs several times more.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_write_info(png, info);
    for (int y = 0; y < frame.height; ++y) {
        const std::uint32_t* pixels = frame.pixels + static_cast<std::ptrdiff_t>(y) * frame.width;
        for (int x = 0; x < frame.width; ++x) {
            const std::uint32_t p = pixels[x];
            row[3 * x] = static_cast<png_byte>(p >> 16);
            row[3 * x + 1] = static_cast<png_byte>(p >> 8);
            row[3 * x + 2] = static_cast<png_byte>(p);
        }
        png_write_row(png, row);
    }
    png_write_end(png, info);
    return true;
}

// ---------------------------------------------------------------------------------------------------------
// FFmpeg helpers

std::string av_error(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return text;
}

void check(int code, const char* what) {
    if (code < 0) throw std::runtime_error(std::string(what) + ": " + av_error(code));
}

struct CodecContextDeleter {
    void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
    void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
    void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsDeleter {
    void operator()(SwsContext* s) const { sws_freeContext(s); }
};
struct GraphDeleter {
    void operator()(AVFilterGraph* g) const { avfilter_graph_free(&g); }
};
struct InOutDeleter {
    void operator()(AVFilterInOut* io) const { avfilter_inout_free(&io); }
};
using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using SwsPtr = std::unique_ptr<SwsContext, SwsDeleter>;
using GraphPtr = std::unique_ptr<AVFilterGraph, GraphDeleter>;
using InOutPtr = std::unique_ptr<AVFilterInOut, InOutDeleter>;

FramePtr allocate_frame(AVPixelFormat format, int width, int height) {
    FramePtr frame(av_frame_alloc());
    if (!frame) throw std::bad_alloc();
    frame->format = format;
    frame->width = width;
    frame->height = height;
    check(av_frame_get_buffer(frame.get(), 0), "cannot allocate a video frame");
    return frame;
}

// A muxer writing into memory: a custom AVIOContext over a std::string that can seek (the MP4 muxer goes
// back to fill in sizes once it knows them).
#if LIBAVFORMAT_VERSION_MAJOR >= 61
using WriteBuffer = const std::uint8_t*;
#else
using WriteBuffer = std::uint8_t*;
#endif

class MemoryMuxer {
public:
    MemoryMuxer(const char* format_name) {
        AVFormatContext* format = nullptr;
        check(avformat_alloc_output_context2(&format, nullptr, format_name, nullptr), "no muxer");
        format_.reset(format);
        constexpr int kBufferSize = 1 << 16;
        auto* buffer = static_cast<unsigned char*>(av_malloc(kBufferSize));
        if (buffer == nullptr) throw std::bad_alloc();
        io_.reset(avio_alloc_context(buffer, kBufferSize, 1, this, nullptr, &MemoryMuxer::write, &MemoryMuxer::seek));
        if (!io_) {
            av_free(buffer);
            throw std::bad_alloc();
        }
        format_->pb = io_.get();
        format_->flags |= AVFMT_FLAG_CUSTOM_IO;
        // The MP4 muxer's "faststart" moves the index (moov) before the data once both are written: it
        // reads the file back through io_open. Give it a reader over these same bytes.
        format_->opaque = this;
        format_->io_open = &MemoryMuxer::open_reader;
        format_->io_close2 = &MemoryMuxer::close_reader;
    }

    AVFormatContext* format() { return format_.get(); }
    bool needs_global_header() const { return (format_->oformat->flags & AVFMT_GLOBALHEADER) != 0; }

    // After av_write_trailer: the file.
    std::string take() {
        avio_flush(io_.get());
        return std::move(bytes_);
    }

private:
    static int write(void* opaque, WriteBuffer data, int size) {
        auto* self = static_cast<MemoryMuxer*>(opaque);
        const auto n = static_cast<std::size_t>(size);
        if (self->position_ + n > self->bytes_.size()) self->bytes_.resize(self->position_ + n);
        std::memcpy(self->bytes_.data() + self->position_, data, n);
        self->position_ += n;
        return size;
    }
    // A reader of the bytes written so far, with its own position, for the muxer's second pass.
    struct Reader {
        const std::string* bytes;
        std::size_t position = 0;
    };
    static int read(void* opaque, std::uint8_t* data, int size) {
        auto* r = static_cast<Reader*>(opaque);
        if (r->position >= r->bytes->size()) return AVERROR_EOF;
        const std::size_t n = std::min(static_cast<std::size_t>(size), r->bytes->size() - r->position);
        std::memcpy(data, r->bytes->data() + r->position, n);
        r->position += n;
        return static_cast<int>(n);
    }
    static std::int64_t seek_reader(void* opaque, std::int64_t offset, int whence) {
        auto* r = static_cast<Reader*>(opaque);
        const auto size = static_cast<std::int64_t>(r->bytes->size());
        std::int64_t target = 0;
        switch (whence & ~AVSEEK_FORCE) {
            case AVSEEK_SIZE: return size;
            case SEEK_SET: target = offset; break;
            case SEEK_CUR: target = static_cast<std::int64_t>(r->position) + offset; break;
            case SEEK_END: target = size + offset; break;
            default: return AVERROR(EINVAL);
        }
        if (target < 0) return AVERROR(EINVAL);
        r->position = static_cast<std::size_t>(target);
        return target;
    }
    static int open_reader(AVFormatContext* s, AVIOContext** pb, const char*, int flags, AVDictionary**) {
        if ((flags & AVIO_FLAG_WRITE) != 0) return AVERROR(ENOSYS);  // only the read-back is ours to give
        auto* self = static_cast<MemoryMuxer*>(s->opaque);
        avio_flush(self->io_.get());
        constexpr int kBufferSize = 1 << 16;
        auto* buffer = static_cast<unsigned char*>(av_malloc(kBufferSize));
        if (buffer == nullptr) return AVERROR(ENOMEM);
        auto* reader = new (std::nothrow) Reader{&self->bytes_};
        *pb = reader == nullptr ? nullptr
                                : avio_alloc_context(buffer, kBufferSize, 0, reader, &MemoryMuxer::read, nullptr,
                                                     &MemoryMuxer::seek_reader);
        if (*pb == nullptr) {
            delete reader;
            av_free(buffer);
            return AVERROR(ENOMEM);
        }
        return 0;
    }
    static int close_reader(AVFormatContext*, AVIOContext* pb) {
        if (pb == nullptr) return 0;
        delete static_cast<Reader*>(pb->opaque);
        av_freep(&pb->buffer);
        avio_context_free(&pb);
        return 0;
    }

    static std::int64_t seek(void* opaque, std::int64_t offset, int whence) {
        auto* self = static_cast<MemoryMuxer*>(opaque);
        const auto size = static_cast<std::int64_t>(self->bytes_.size());
        std::int64_t target = 0;
        switch (whence & ~AVSEEK_FORCE) {
            case AVSEEK_SIZE: return size;
            case SEEK_SET: target = offset; break;
            case SEEK_CUR: target = static_cast<std::int64_t>(self->position_) + offset; break;
            case SEEK_END: target = size + offset; break;
            default: return AVERROR(EINVAL);
        }
        if (target < 0) return AVERROR(EINVAL);
        self->position_ = static_cast<std::size_t>(target);
        return target;
    }

    struct FormatDeleter {
        void operator()(AVFormatContext* f) const { avformat_free_context(f); }
    };
    struct IoDeleter {
        void operator()(AVIOContext* io) const {
            av_freep(&io->buffer);
            avio_context_free(&io);
        }
    };
    std::string bytes_;
    std::size_t position_ = 0;
    std::unique_ptr<AVFormatContext, FormatDeleter> format_;
    std::unique_ptr<AVIOContext, IoDeleter> io_;
};

// FFmpeg and x264 print their settings and statistics on stderr at "info" level; keep them to errors, so
// that a run prints only its own progress (FFmpeg's log level is global: set once).
void quiet_ffmpeg() {
    static std::once_flag once;
    std::call_once(once, [] { av_log_set_level(AV_LOG_ERROR); });
}

AVRational frame_rate(double fps) {
    quiet_ffmpeg();
    if (!(fps > 0.0) || !std::isfinite(fps)) throw std::invalid_argument("the frame rate must be positive");
    return av_d2q(fps, 1001000);
}

// Sends `frame` (nullptr: flush) and writes every packet the encoder gives, each with its duration.
void encode(AVCodecContext* codec, AVStream* stream, AVFormatContext* format, const AVFrame* frame,
            AVPacket* packet, const std::function<void(AVPacket*)>& set_timing) {
    check(avcodec_send_frame(codec, frame), "cannot encode a frame");
    for (;;) {
        const int status = avcodec_receive_packet(codec, packet);
        if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return;
        check(status, "cannot encode a frame");
        set_timing(packet);
        packet->stream_index = stream->index;
        check(av_interleaved_write_frame(format, packet), "cannot write a packet");
    }
}

// RGB to Y'CbCr 4:2:0 with the BT.709 matrix, limited range (Y' 16..235, Cb and Cr 16..240), as the MP4's
// tags say: Y' = 16 + 219/255 (0.2126 R + 0.7152 G + 0.0722 B), Cb and Cr from the 2 x 2 block's mean
// colour, 224/255 (B - Y') / 1.8556 and 224/255 (R - Y') / 1.5748 around 128. Fixed point with 16 fraction
// bits; each row of coefficients of Cb and Cr sums to 0, so grey stays exactly 128. (swscale does the same
// in 5 ms a 720p frame; this takes about a third of that.)
void rgb_to_yuv420_bt709(FrameView frame, AVFrame* yuv) {
    constexpr std::int32_t kYr = 11966, kYg = 40254, kYb = 4064;         // 0.2126, 0.7152, 0.0722 x 219/255
    constexpr std::int32_t kCbR = -6596, kCbG = -22189, kCbB = 28785;    // / 1.8556 x 224/255
    constexpr std::int32_t kCrR = 28785, kCrG = -26145, kCrB = -2640;    // / 1.5748 x 224/255
    constexpr std::int32_t kHalf = 1 << 15, kLumaOffset = 16 << 16, kChromaOffset = 128 << 16;
    auto r = [](std::uint32_t p) { return static_cast<std::int32_t>((p >> 16) & 0xFF); };
    auto g = [](std::uint32_t p) { return static_cast<std::int32_t>((p >> 8) & 0xFF); };
    auto b = [](std::uint32_t p) { return static_cast<std::int32_t>(p & 0xFF); };
    auto luma = [&](std::uint32_t p) {
        return static_cast<std::uint8_t>((kYr * r(p) + kYg * g(p) + kYb * b(p) + kLumaOffset + kHalf) >> 16);
    };
    for (int y = 0; y < frame.height; y += 2) {
        const std::uint32_t* top = frame.pixels + static_cast<std::ptrdiff_t>(y) * frame.width;
        const std::uint32_t* bottom = top + frame.width;
        std::uint8_t* luma_top = yuv->data[0] + static_cast<std::ptrdiff_t>(y) * yuv->linesize[0];
        std::uint8_t* luma_bottom = luma_top + yuv->linesize[0];
        std::uint8_t* cb = yuv->data[1] + static_cast<std::ptrdiff_t>(y / 2) * yuv->linesize[1];
        std::uint8_t* cr = yuv->data[2] + static_cast<std::ptrdiff_t>(y / 2) * yuv->linesize[2];
        for (int x = 0; x < frame.width; x += 2) {
            const std::uint32_t a = top[x], b1 = top[x + 1], c = bottom[x], d = bottom[x + 1];
            luma_top[x] = luma(a);
            luma_top[x + 1] = luma(b1);
            luma_bottom[x] = luma(c);
            luma_bottom[x + 1] = luma(d);
            const std::int32_t rs = r(a) + r(b1) + r(c) + r(d), gs = g(a) + g(b1) + g(c) + g(d),
                               bs = b(a) + b(b1) + b(c) + b(d);  // four times the block's mean
            cb[x / 2] = static_cast<std::uint8_t>((kCbR * rs + kCbG * gs + kCbB * bs + 4 * (kChromaOffset + kHalf)) >> 18);
            cr[x / 2] = static_cast<std::uint8_t>((kCrR * rs + kCrG * gs + kCrB * bs + 4 * (kChromaOffset + kHalf)) >> 18);
        }
    }
}

}  // namespace

std::string encode_png(FrameView frame, int zlib_level) {
    PngWrite w;
    w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (w.png == nullptr) throw std::bad_alloc();
    w.info = png_create_info_struct(w.png);
    if (w.info == nullptr) throw std::bad_alloc();
    std::string bytes;
    bytes.reserve(static_cast<std::size_t>(frame.width) * frame.height / 4);
    png_set_write_fn(w.png, &bytes, append_to_string, nullptr);
    std::vector<png_byte> row(static_cast<std::size_t>(frame.width) * 3);
    if (!write_png_rows(w.png, w.info, frame, row.data(), zlib_level))
        throw std::runtime_error("libpng could not encode a frame");
    return bytes;
}

// ---------------------------------------------------------------------------------------------------------
// MP4

struct Mp4Encoder::State {
    MemoryMuxer muxer{"mp4"};
    CodecContextPtr codec;
    AVStream* stream = nullptr;
    FramePtr yuv;
    PacketPtr packet{av_packet_alloc()};
    std::int64_t next_pts = 0;
    int width, height;
};

Mp4Encoder::Mp4Encoder(int width, int height, double fps) : state_(std::make_unique<State>()) {
    State& s = *state_;
    if (width < 2 || height < 2 || width % 2 != 0 || height % 2 != 0)
        throw std::invalid_argument("H.264 in 4:2:0 needs an even width and height");
    s.width = width;
    s.height = height;
    const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
    if (x264 == nullptr) throw std::runtime_error("this FFmpeg has no libx264 encoder (libavcodec built without it)");
    s.codec.reset(avcodec_alloc_context3(x264));
    if (!s.codec || !s.packet) throw std::bad_alloc();
    AVCodecContext* c = s.codec.get();
    const AVRational rate = frame_rate(fps);
    c->width = width;
    c->height = height;
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->framerate = rate;
    c->time_base = av_inv_q(rate);
    c->gop_size = std::max(1, static_cast<int>(std::lround(2 * fps)));  // a key frame every 2 s, for seeking
    c->color_primaries = AVCOL_PRI_BT709;
    c->color_trc = AVCOL_TRC_BT709;
    c->colorspace = AVCOL_SPC_BT709;
    c->color_range = AVCOL_RANGE_MPEG;
    c->chroma_sample_location = AVCHROMA_LOC_CENTER;  // chroma is each 2 x 2 block's mean
    if (s.muxer.needs_global_header()) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    // superfast, the fastest preset that keeps CABAC and the 8x8 transform: ultrafast takes a fifth fewer
    // instructions (valgrind, 12 frames) for a third more bytes. No B-frames: on frames that are mostly
    // still they save nothing (the file came out 4 % smaller without), and each one in flight holds a frame
    // (26 MB less at the peak). No partitions below 16 x 16 for inter blocks: a quarter less time for 2 %
    // more bytes. One thread: the animation already runs one encoder per core.
    c->thread_count = 1;
    AVDictionary* options = nullptr;
    av_dict_set(&options, "preset", "superfast", 0);
    av_dict_set(&options, "crf", "20", 0);
    av_dict_set(&options, "x264-params", "bframes=0:partitions=none", 0);
    const int opened = avcodec_open2(c, x264, &options);
    av_dict_free(&options);
    check(opened, "cannot open the H.264 encoder");

    s.stream = avformat_new_stream(s.muxer.format(), nullptr);
    if (s.stream == nullptr) throw std::bad_alloc();
    check(avcodec_parameters_from_context(s.stream->codecpar, c), "cannot set the stream's parameters");
    s.stream->time_base = c->time_base;
    s.stream->avg_frame_rate = rate;
    // moov before mdat, so that a browser streaming the file, or slide software, can play it before it
    // has all of it.
    AVDictionary* muxer_options = nullptr;
    av_dict_set(&muxer_options, "movflags", "+faststart", 0);
    const int header = avformat_write_header(s.muxer.format(), &muxer_options);
    av_dict_free(&muxer_options);
    check(header, "cannot write the MP4 header");

    s.yuv = allocate_frame(AV_PIX_FMT_YUV420P, width, height);
    s.yuv->color_primaries = AVCOL_PRI_BT709;
    s.yuv->color_trc = AVCOL_TRC_BT709;
    s.yuv->colorspace = AVCOL_SPC_BT709;
    s.yuv->color_range = AVCOL_RANGE_MPEG;
}

Mp4Encoder::~Mp4Encoder() = default;

void Mp4Encoder::add(FrameView frame) {
    State& s = *state_;
    if (frame.width != s.width || frame.height != s.height) throw std::invalid_argument("a frame of another size");
    check(av_frame_make_writable(s.yuv.get()), "cannot reuse the video frame");
    rgb_to_yuv420_bt709(frame, s.yuv.get());
    s.yuv->pts = s.next_pts++;
    AVCodecContext* c = s.codec.get();
    AVStream* stream = s.stream;
    encode(c, stream, s.muxer.format(), s.yuv.get(), s.packet.get(), [c, stream](AVPacket* p) {
        p->duration = 1;  // one frame, in the codec's time base 1/fps
        av_packet_rescale_ts(p, c->time_base, stream->time_base);
    });
}

std::string Mp4Encoder::finish() {
    State& s = *state_;
    AVCodecContext* c = s.codec.get();
    AVStream* stream = s.stream;
    encode(c, stream, s.muxer.format(), nullptr, s.packet.get(), [c, stream](AVPacket* p) {
        p->duration = 1;
        av_packet_rescale_ts(p, c->time_base, stream->time_base);
    });
    check(av_write_trailer(s.muxer.format()), "cannot finish the MP4");
    return s.muxer.take();
}

// ---------------------------------------------------------------------------------------------------------
// GIF

namespace {

// A frame kept until the GIF's palette exists, as its difference from the frame before: pairs of runs,
// [unchanged pixels, changed pixels, the changed pixels...]. Between two frames of the animation only the
// moving mechanism, a few numbers and the cursor change, so a frame takes a tenth of its size or less.
std::vector<std::uint32_t> difference(const std::uint32_t* frame, const std::uint32_t* previous, std::size_t n) {
    std::vector<std::uint32_t> out;
    std::size_t i = 0;
    while (i < n) {
        std::size_t same = i;
        if (previous != nullptr)
            while (same < n && frame[same] == previous[same]) ++same;
        std::size_t changed = same;
        // A changed run ends at the first stretch of 4 unchanged pixels (shorter stretches cost less inline).
        while (changed < n) {
            if (previous != nullptr && frame[changed] == previous[changed]) {
                std::size_t k = changed;
                while (k < n && k < changed + 4 && frame[k] == previous[k]) ++k;
                if (k == n || k == changed + 4) break;
                changed = k;
            } else {
                ++changed;
            }
        }
        out.push_back(static_cast<std::uint32_t>(same - i));
        out.push_back(static_cast<std::uint32_t>(changed - same));
        out.insert(out.end(), frame + same, frame + changed);
        i = changed;
    }
    return out;
}

// Applies a difference to the frame before, in place.
void apply_difference(const std::vector<std::uint32_t>& d, std::uint32_t* frame) {
    std::size_t i = 0, at = 0;
    while (at < d.size()) {
        i += d[at];
        const std::size_t changed = d[at + 1];
        std::copy_n(d.begin() + static_cast<std::ptrdiff_t>(at + 2), changed, frame + i);
        i += changed;
        at += 2 + changed;
    }
}

// A filter graph of named buffer sources and one sink of `formats`, from a description such as
// "[in]palettegen=stats_mode=diff[out]".
struct FilterGraph {
    GraphPtr graph{avfilter_graph_alloc()};
    std::vector<AVFilterContext*> sources;
    AVFilterContext* sink = nullptr;

    FilterGraph(const std::vector<std::pair<std::string, std::string>>& named_sources, const std::string& filters,
                const std::vector<AVPixelFormat>& formats) {
        if (!graph) throw std::bad_alloc();
        InOutPtr outputs;  // the sources' open pads, chained
        for (auto it = named_sources.rbegin(); it != named_sources.rend(); ++it) {
            AVFilterContext* source = nullptr;
            check(avfilter_graph_create_filter(&source, avfilter_get_by_name("buffer"), it->first.c_str(),
                                               it->second.c_str(), nullptr, graph.get()),
                  "cannot make a frame source for the GIF");
            sources.insert(sources.begin(), source);
            InOutPtr pad(avfilter_inout_alloc());
            if (!pad) throw std::bad_alloc();
            pad->name = av_strdup(it->first.c_str());
            pad->filter_ctx = source;
            pad->next = outputs.release();
            outputs = std::move(pad);
        }
        check(avfilter_graph_create_filter(&sink, avfilter_get_by_name("buffersink"), "out", nullptr, nullptr, graph.get()),
              "cannot make the GIF's frame sink");
        std::vector<AVPixelFormat> list = formats;
        list.push_back(AV_PIX_FMT_NONE);
        check(av_opt_set_int_list(sink, "pix_fmts", list.data(), AV_PIX_FMT_NONE, AV_OPT_SEARCH_CHILDREN),
              "cannot choose the GIF filters' output format");
        InOutPtr inputs(avfilter_inout_alloc());
        if (!inputs) throw std::bad_alloc();
        inputs->name = av_strdup("out");
        inputs->filter_ctx = sink;
        AVFilterInOut* raw_inputs = inputs.release();
        AVFilterInOut* raw_outputs = outputs.release();
        const int parsed = avfilter_graph_parse_ptr(graph.get(), filters.c_str(), &raw_inputs, &raw_outputs, nullptr);
        inputs.reset(raw_inputs);
        outputs.reset(raw_outputs);
        check(parsed, "cannot build the GIF filters");
        check(avfilter_graph_config(graph.get(), nullptr), "cannot configure the GIF filters");
    }

    void push(int source, AVFrame* frame) {  // nullptr: the end of that source's stream
        check(av_buffersrc_add_frame_flags(sources[static_cast<std::size_t>(source)], frame, AV_BUFFERSRC_FLAG_PUSH),
              "the GIF filters failed");
    }
    // A frame from the sink, or false when it has none yet (or no more).
    bool pull(AVFrame* frame) {
        const int status = av_buffersink_get_frame(sink, frame);
        if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return false;
        check(status, "the GIF filters failed");
        return true;
    }
};

std::string buffer_arguments(int width, int height, AVRational time_base) {
    return "video_size=" + std::to_string(width) + "x" + std::to_string(height) +
           ":pix_fmt=" + std::to_string(static_cast<int>(AV_PIX_FMT_RGB32)) + ":time_base=" +
           std::to_string(time_base.num) + "/" + std::to_string(time_base.den) + ":pixel_aspect=1/1";
}

}  // namespace

struct GifEncoder::State {
    double fps;
    AVRational time_base;         // of the frames: 1/fps
    int width, height;            // of the frames given
    int gif_width, gif_height;    // of the GIF
    int factor = 0;               // > 0: the GIF is the frames reduced by this whole factor (box filter)
    SwsPtr to_gif;                // otherwise: swscale's area filter
    std::unique_ptr<FilterGraph> statistics;  // palettegen, fed as the frames come
    std::vector<std::vector<std::uint32_t>> held;  // the frames at the GIF's size, as differences
    // The frame being added and the one before it (what its difference is from), at the GIF's size. Reused:
    // a fresh megabyte per frame, freed while the small differences are kept, fragments the heap and the
    // process's memory grows by a frame per frame.
    std::vector<std::uint32_t> current, last;
    bool has_last = false;
    // The frames handed to the filters come from a pool for the same reason.
    struct PoolDeleter {
        void operator()(AVBufferPool* p) const { av_buffer_pool_uninit(&p); }
    };
    std::unique_ptr<AVBufferPool, PoolDeleter> pool;
    MemoryMuxer muxer{"gif"};
    CodecContextPtr codec;
    AVStream* stream = nullptr;
    PacketPtr packet{av_packet_alloc()};
    FramePtr filtered{av_frame_alloc()};

    // The GIF's frame k starts at round(100 k / fps) centiseconds: whole delays that add up to the duration.
    std::int64_t centiseconds(std::int64_t k) const { return std::llround(100.0 * static_cast<double>(k) / fps); }

    // Palette from a sample (add_palette_sample): then each frame is mapped and encoded as it comes.
    bool sampled = false;
    std::unique_ptr<FilterGraph> streaming;  // paletteuse, once the sample's palette exists
    std::int64_t added = 0;                  // frames given to add()
    std::int64_t added_samples = 0;
    // The frame mapped last, waiting for the start of the next shown frame, which gives its delay.
    FramePtr pending;
    std::int64_t pending_start = -1, last_start = -1;

    FramePtr frame_of(const std::vector<std::uint32_t>& pixels, std::int64_t pts) const {
        FramePtr f(av_frame_alloc());
        if (!f) throw std::bad_alloc();
        f->format = AV_PIX_FMT_RGB32;
        f->width = gif_width;
        f->height = gif_height;
        f->buf[0] = av_buffer_pool_get(pool.get());
        if (f->buf[0] == nullptr) throw std::bad_alloc();
        f->data[0] = f->buf[0]->data;
        f->linesize[0] = gif_width * 4;
        std::copy(pixels.begin(), pixels.end(), reinterpret_cast<std::uint32_t*>(f->data[0]));
        f->pts = pts;
        return f;
    }

    void open_encoder() {
        const AVCodec* gif = avcodec_find_encoder(AV_CODEC_ID_GIF);
        if (gif == nullptr) throw std::runtime_error("this FFmpeg has no GIF encoder");
        codec.reset(avcodec_alloc_context3(gif));
        if (!codec) throw std::bad_alloc();
        codec->width = gif_width;
        codec->height = gif_height;
        codec->pix_fmt = AV_PIX_FMT_PAL8;
        codec->time_base = AVRational{1, 100};
        check(avcodec_open2(codec.get(), gif, nullptr), "cannot open the GIF encoder");
        stream = avformat_new_stream(muxer.format(), nullptr);
        if (stream == nullptr) throw std::bad_alloc();
        check(avcodec_parameters_from_context(stream->codecpar, codec.get()), "cannot set the stream's parameters");
        stream->time_base = codec->time_base;
        AVDictionary* raw = nullptr;
        av_dict_set(&raw, "loop", "0", 0);  // loop for ever
        const int written = avformat_write_header(muxer.format(), &raw);
        av_dict_free(&raw);
        check(written, "cannot write the GIF header");
    }

    // A GIF delay is whole centiseconds, and browsers show a delay under 2 cs as 10 cs; above 50 fps some
    // frames cannot have a delay of their own. So frame k is shown only if it starts at least 2 cs after
    // the frame shown before it (every frame up to 50 fps); a frame not shown is dropped, and the delays
    // still add up to frames / fps. (Before issue 14, two frames at the same centisecond above 100 fps made
    // the muxer fail after every frame was rendered.) Each shown frame waits for the next one's start.
    void encode_paletted(FramePtr frame) {
        const std::int64_t start = centiseconds(frame->pts);  // pts in 1/fps
        if (last_start >= 0 && start < last_start + 2) return;
        last_start = start;
        flush_pending(start);
        frame->pts = start;
        pending = std::move(frame);
        pending_start = start;
    }
    // Encodes the pending frame, shown until `end` [cs].
    void flush_pending(std::int64_t end) {
        if (!pending) return;
        const std::int64_t duration = std::max<std::int64_t>(1, end - pending_start);
        encode(codec.get(), stream, muxer.format(), pending.get(), packet.get(),
               [duration](AVPacket* p) { p->duration = duration; });
        pending.reset();
    }
    // The frames at the GIF's size: `small` (reused) from `frame`.
    void reduce(FrameView frame, std::vector<std::uint32_t>& small) const;

    // Ends palettegen's statistics and gives the graph that maps frames to its palette.
    std::unique_ptr<FilterGraph> make_mapping() {
        statistics->push(0, nullptr);
        FramePtr palette(av_frame_alloc());
        if (!palette) throw std::bad_alloc();
        if (!statistics->pull(palette.get())) throw std::runtime_error("palettegen gave no palette");
        statistics.reset();
        // Ordered (Bayer) dithering: a fixed pattern, so that what does not move stays the same from frame to
        // frame (error diffusion makes still areas shimmer and defeats the GIF's frame-difference packing), at
        // a fraction of error diffusion's cost; diff_mode=rectangle maps only the part of a frame that changed.
        auto mapping = std::make_unique<FilterGraph>(
            std::vector<std::pair<std::string, std::string>>{
                {"frames", buffer_arguments(gif_width, gif_height, time_base)},
                {"palette", buffer_arguments(palette->width, palette->height, time_base)}},
            "[frames][palette]paletteuse=dither=bayer:bayer_scale=3:diff_mode=rectangle[out]",
            std::vector<AVPixelFormat>{AV_PIX_FMT_PAL8});
        palette->pts = 0;
        mapping->push(1, palette.get());
        mapping->push(1, nullptr);
        return mapping;
    }
    void start_streaming() { streaming = make_mapping(); }
};

GifEncoder::GifEncoder(int width, int height, double fps, int gif_width) : state_(std::make_unique<State>()) {
    State& s = *state_;
    if (gif_width < 2 || gif_width > width) throw std::invalid_argument("the GIF's width must be in [2, the frames' width]");
    if (!s.packet || !s.filtered) throw std::bad_alloc();
    s.width = width;
    s.height = height;
    s.gif_width = gif_width;
    // A whole reduction factor (1280 -> 640) is an exact box filter over f x f pixels, several times faster
    // than swscale's filters and as sharp for line art at half size; any other width goes through swscale.
    if (width % gif_width == 0 && height % (width / gif_width) == 0) {
        s.factor = width / gif_width;
        s.gif_height = height / s.factor;
    } else {
        s.gif_height = std::max(1, static_cast<int>(std::lround(static_cast<double>(height) * gif_width / width)));
        s.to_gif.reset(sws_getContext(width, height, AV_PIX_FMT_RGB32, gif_width, s.gif_height, AV_PIX_FMT_RGB32, SWS_AREA,
                                      nullptr, nullptr, nullptr));
        if (!s.to_gif) throw std::runtime_error("swscale cannot scale the frames to the GIF's size");
    }
    s.fps = fps;
    s.time_base = av_inv_q(frame_rate(fps));
    const std::size_t pixels = static_cast<std::size_t>(gif_width) * static_cast<std::size_t>(s.gif_height);
    s.current.resize(pixels);
    s.last.resize(pixels);
    s.pool.reset(av_buffer_pool_init(pixels * 4 + AV_INPUT_BUFFER_PADDING_SIZE, nullptr));
    if (!s.pool) throw std::bad_alloc();
    s.statistics = std::make_unique<FilterGraph>(
        std::vector<std::pair<std::string, std::string>>{{"in", buffer_arguments(gif_width, s.gif_height, s.time_base)}},
        "[in]palettegen=stats_mode=diff[out]", std::vector<AVPixelFormat>{AV_PIX_FMT_RGB32});
    s.open_encoder();
}

GifEncoder::~GifEncoder() = default;

void GifEncoder::State::reduce(FrameView frame, std::vector<std::uint32_t>& small) const {
    const State& s = *this;
    if (frame.width != s.width || frame.height != s.height) throw std::invalid_argument("a frame of another size");
    if (s.factor == 2) {
        // Halving, the default: the four bytes of a pixel summed two at a time in 16-bit lanes of one word
        // (at most 4 x 255 each, so no lane overflows), rounded, shifted back.
        constexpr std::uint32_t kLanes = 0x00FF00FFu;
        for (int y = 0; y < s.gif_height; ++y) {
            const std::uint32_t* top = frame.pixels + static_cast<std::ptrdiff_t>(2 * y) * frame.width;
            const std::uint32_t* bottom = top + frame.width;
            std::uint32_t* out = small.data() + static_cast<std::ptrdiff_t>(y) * s.gif_width;
            for (int x = 0; x < s.gif_width; ++x) {
                const std::uint32_t a = top[2 * x], b = top[2 * x + 1], c = bottom[2 * x], d = bottom[2 * x + 1];
                const std::uint32_t even = (a & kLanes) + (b & kLanes) + (c & kLanes) + (d & kLanes) + 0x00020002u;
                const std::uint32_t odd =
                    ((a >> 8) & kLanes) + ((b >> 8) & kLanes) + ((c >> 8) & kLanes) + ((d >> 8) & kLanes) + 0x00020002u;
                out[x] = ((even >> 2) & kLanes) | (((odd >> 2) & kLanes) << 8);
            }
        }
    } else if (s.factor > 0) {
        const int f = s.factor;
        const std::uint32_t area = static_cast<std::uint32_t>(f * f);
        for (int y = 0; y < s.gif_height; ++y) {
            std::uint32_t* out = small.data() + static_cast<std::ptrdiff_t>(y) * s.gif_width;
            for (int x = 0; x < s.gif_width; ++x) {
                std::uint32_t sum[4] = {0, 0, 0, 0};
                for (int dy = 0; dy < f; ++dy) {
                    const std::uint32_t* row = frame.pixels + static_cast<std::ptrdiff_t>(y * f + dy) * frame.width + x * f;
                    for (int dx = 0; dx < f; ++dx)
                        for (int c = 0; c < 4; ++c) sum[c] += (row[dx] >> (8 * c)) & 0xFFu;
                }
                std::uint32_t pixel = 0;
                for (int c = 0; c < 4; ++c) pixel |= ((sum[c] + area / 2) / area) << (8 * c);
                out[x] = pixel;
            }
        }
    } else {
        const std::uint8_t* source[1] = {reinterpret_cast<const std::uint8_t*>(frame.pixels)};
        const int stride[1] = {frame.width * 4};
        std::uint8_t* target[1] = {reinterpret_cast<std::uint8_t*>(small.data())};
        const int target_stride[1] = {s.gif_width * 4};
        sws_scale(s.to_gif.get(), source, stride, 0, frame.height, target, target_stride);
    }
}

void GifEncoder::add_palette_sample(FrameView frame) {
    State& s = *state_;
    if (s.added > 0) throw std::logic_error("GifEncoder: a palette sample after the first frame");
    s.reduce(frame, s.current);
    // palettegen's stats_mode=diff counts what changed from the sample before: the first in full.
    FramePtr counted = s.frame_of(s.current, s.added_samples++);
    s.statistics->push(0, counted.get());
    s.sampled = true;
}

void GifEncoder::add(FrameView frame) {
    State& s = *state_;
    std::vector<std::uint32_t>& small = s.current;
    s.reduce(frame, small);
    if (s.sampled) {
        // The palette exists (from the sample): map this frame and encode it now; nothing is held.
        if (!s.streaming) s.start_streaming();
        FramePtr f = s.frame_of(small, s.added++);
        s.streaming->push(0, f.get());
        for (;;) {
            FramePtr out(av_frame_alloc());
            if (!out) throw std::bad_alloc();
            if (!s.streaming->pull(out.get())) break;
            s.encode_paletted(std::move(out));
        }
        return;
    }
    ++s.added;
    // palettegen counts the colours now; the frame itself waits, small, for the palette.
    FramePtr counted = s.frame_of(small, static_cast<std::int64_t>(s.held.size()));
    s.statistics->push(0, counted.get());
    s.held.push_back(difference(small.data(), s.has_last ? s.last.data() : nullptr, small.size()));
    std::swap(s.current, s.last);
    s.has_last = true;
}

std::string GifEncoder::finish() {
    State& s = *state_;
    if (s.sampled) {
        if (!s.streaming) s.start_streaming();  // no frame came
        s.streaming->push(0, nullptr);
        for (;;) {
            FramePtr out(av_frame_alloc());
            if (!out) throw std::bad_alloc();
            if (!s.streaming->pull(out.get())) break;
            s.encode_paletted(std::move(out));
        }
        s.flush_pending(s.centiseconds(s.added));
        encode(s.codec.get(), s.stream, s.muxer.format(), nullptr, s.packet.get(), [](AVPacket*) {});
        check(av_write_trailer(s.muxer.format()), "cannot finish the GIF");
        return s.muxer.take();
    }
    const std::unique_ptr<FilterGraph> mapping_graph = s.make_mapping();
    FilterGraph& mapping = *mapping_graph;

    // Mapping the frames to the palette and encoding them run on two threads: they take about the same
    // time, and when this runs every other encoder is done, so the second core is free.
    std::mutex mutex;
    std::condition_variable changed;
    std::deque<FramePtr> mapped;
    bool mapping_done = false, stop = false;
    std::exception_ptr mapping_error;
    std::thread mapper([&] {
        try {
            std::vector<std::uint32_t>& frame = s.current;
            auto hand_over = [&] {
                for (;;) {
                    FramePtr out(av_frame_alloc());
                    if (!out) throw std::bad_alloc();
                    if (!mapping.pull(out.get())) return;
                    std::lock_guard lock(mutex);
                    mapped.push_back(std::move(out));
                    changed.notify_one();
                }
            };
            for (std::size_t k = 0; k < s.held.size(); ++k) {
                {
                    std::lock_guard lock(mutex);
                    if (stop) break;
                }
                apply_difference(s.held[k], frame.data());
                std::vector<std::uint32_t>().swap(s.held[k]);  // freed as it goes
                FramePtr f = s.frame_of(frame, static_cast<std::int64_t>(k));
                mapping.push(0, f.get());
                hand_over();
            }
            mapping.push(0, nullptr);
            hand_over();
        } catch (...) {
            mapping_error = std::current_exception();
        }
        std::lock_guard lock(mutex);
        mapping_done = true;
        changed.notify_one();
    });
    try {
        for (;;) {
            FramePtr next;
            {
                std::unique_lock lock(mutex);
                changed.wait(lock, [&] { return !mapped.empty() || mapping_done; });
                if (mapped.empty()) break;
                next = std::move(mapped.front());
                mapped.pop_front();
            }
            s.encode_paletted(std::move(next));
        }
    } catch (...) {
        {
            std::lock_guard lock(mutex);
            stop = true;
        }
        mapper.join();
        throw;
    }
    mapper.join();
    if (mapping_error) std::rethrow_exception(mapping_error);
    s.flush_pending(s.centiseconds(static_cast<std::int64_t>(s.held.size())));
    encode(s.codec.get(), s.stream, s.muxer.format(), nullptr, s.packet.get(), [](AVPacket*) {});
    check(av_write_trailer(s.muxer.format()), "cannot finish the GIF");
    return s.muxer.take();
}

}  // namespace equibal::render
