#include "animation_encoders.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <csetjmp>
#include <cstring>
#include <functional>
#include <mutex>
#include <stdexcept>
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

// libpng reports errors by longjmp to here: only trivially destructible locals live in this frame.
bool write_png_rows(png_structp png, png_infop info, png_bytep* rows, int width, int height, int level) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, level);
    // The "up" filter alone: rows of line art repeat the row above, and one filter costs a fraction of
    // libpng's adaptive choice among five.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_write_info(png, info);
    // Our words are B, G, R, A in memory on a little-endian machine (A, R, G, B on a big-endian one).
    if constexpr (std::endian::native == std::endian::little) {
        png_set_bgr(png);
        png_set_filler(png, 0, PNG_FILLER_AFTER);  // writing: strip the fourth byte
    } else {
        png_set_filler(png, 0, PNG_FILLER_BEFORE);
    }
    png_write_image(png, rows);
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
    std::vector<png_bytep> rows(static_cast<std::size_t>(frame.height));
    for (int y = 0; y < frame.height; ++y)
        rows[static_cast<std::size_t>(y)] =
            reinterpret_cast<png_bytep>(const_cast<std::uint32_t*>(frame.pixels + static_cast<std::ptrdiff_t>(y) * frame.width));
    if (!write_png_rows(w.png, w.info, rows.data(), frame.width, frame.height, zlib_level))
        throw std::runtime_error("libpng could not encode a frame");
    return bytes;
}

// ---------------------------------------------------------------------------------------------------------
// MP4

struct Mp4Encoder::State {
    MemoryMuxer muxer{"mp4"};
    CodecContextPtr codec;
    AVStream* stream = nullptr;
    SwsPtr to_yuv;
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
    if (s.muxer.needs_global_header()) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* options = nullptr;
    av_dict_set(&options, "preset", "veryfast", 0);
    av_dict_set(&options, "crf", "20", 0);
    av_dict_set(&options, "profile", "high", 0);
    const int opened = avcodec_open2(c, x264, &options);
    av_dict_free(&options);
    check(opened, "cannot open the H.264 encoder");

    s.stream = avformat_new_stream(s.muxer.format(), nullptr);
    if (s.stream == nullptr) throw std::bad_alloc();
    check(avcodec_parameters_from_context(s.stream->codecpar, c), "cannot set the stream's parameters");
    s.stream->time_base = c->time_base;
    s.stream->avg_frame_rate = rate;
    check(avformat_write_header(s.muxer.format(), nullptr), "cannot write the MP4 header");

    // RGB to Y'CbCr with the BT.709 matrix into limited range, as the tags say (swscale's default is BT.601).
    s.to_yuv.reset(sws_getContext(width, height, AV_PIX_FMT_RGB32, width, height, AV_PIX_FMT_YUV420P,
                                  SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr));
    if (!s.to_yuv) throw std::runtime_error("swscale cannot convert RGB to yuv420p");
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(s.to_yuv.get(), bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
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
    const std::uint8_t* source[1] = {reinterpret_cast<const std::uint8_t*>(frame.pixels)};
    const int stride[1] = {frame.width * 4};
    sws_scale(s.to_yuv.get(), source, stride, 0, frame.height, s.yuv->data, s.yuv->linesize);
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

struct GifEncoder::State {
    GraphPtr graph{avfilter_graph_alloc()};
    AVFilterContext* source = nullptr;
    AVFilterContext* sink = nullptr;
    MemoryMuxer muxer{"gif"};
    CodecContextPtr codec;
    AVStream* stream = nullptr;
    PacketPtr packet{av_packet_alloc()};
    FramePtr filtered{av_frame_alloc()};
    double fps;
    std::int64_t next_pts = 0;
    int width, height;

    // The GIF's frame k starts at round(100 k / fps) centiseconds: whole delays that add up to the duration.
    std::int64_t centiseconds(std::int64_t k) const { return std::llround(100.0 * static_cast<double>(k) / fps); }

    void open_encoder() {
        const AVCodec* gif = avcodec_find_encoder(AV_CODEC_ID_GIF);
        if (gif == nullptr) throw std::runtime_error("this FFmpeg has no GIF encoder");
        codec.reset(avcodec_alloc_context3(gif));
        if (!codec) throw std::bad_alloc();
        codec->width = av_buffersink_get_w(sink);
        codec->height = av_buffersink_get_h(sink);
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

    // Encodes every frame the filter graph has ready (all of them, once palettegen has seen the end).
    void drain_filter() {
        for (;;) {
            const int status = av_buffersink_get_frame(sink, filtered.get());
            if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return;
            check(status, "the GIF filters failed");
            const std::int64_t k = filtered->pts;  // in 1/fps
            filtered->pts = centiseconds(k);
            const std::int64_t duration = centiseconds(k + 1) - centiseconds(k);
            encode(codec.get(), stream, muxer.format(), filtered.get(), packet.get(),
                   [duration](AVPacket* p) { p->duration = duration; });
            av_frame_unref(filtered.get());
        }
    }
};

GifEncoder::GifEncoder(int width, int height, double fps, int gif_width) : state_(std::make_unique<State>()) {
    State& s = *state_;
    if (gif_width < 2) throw std::invalid_argument("the GIF must be at least 2 pixels wide");
    if (!s.graph || !s.packet || !s.filtered) throw std::bad_alloc();
    s.width = width;
    s.height = height;
    const AVRational rate = frame_rate(fps);
    s.fps = fps;
    const std::string source_arguments = "video_size=" + std::to_string(width) + "x" + std::to_string(height) +
                                         ":pix_fmt=" + std::to_string(static_cast<int>(AV_PIX_FMT_RGB32)) +
                                         ":time_base=" + std::to_string(rate.den) + "/" + std::to_string(rate.num) +
                                         ":pixel_aspect=1/1";
    check(avfilter_graph_create_filter(&s.source, avfilter_get_by_name("buffer"), "in", source_arguments.c_str(),
                                       nullptr, s.graph.get()),
          "cannot make the GIF's frame source");
    check(avfilter_graph_create_filter(&s.sink, avfilter_get_by_name("buffersink"), "out", nullptr, nullptr,
                                       s.graph.get()),
          "cannot make the GIF's frame sink");
    const AVPixelFormat pal8[] = {AV_PIX_FMT_PAL8, AV_PIX_FMT_NONE};
    check(av_opt_set_int_list(s.sink, "pix_fmts", pal8, AV_PIX_FMT_NONE, AV_OPT_SEARCH_CHILDREN),
          "cannot ask the GIF filters for paletted frames");

    // Lanczos keeps the thin lines crisp at half size; sierra2_4a error diffusion hides the palette's steps
    // in the antialiased edges; diff_mode=rectangle re-dithers only the part of a frame that changed.
    const std::string filters = "scale=" + std::to_string(gif_width) +
                                ":-1:flags=lanczos,split[a][b];[a]palettegen=stats_mode=diff[p];"
                                "[b][p]paletteuse=dither=sierra2_4a:diff_mode=rectangle";
    InOutPtr outputs(avfilter_inout_alloc()), inputs(avfilter_inout_alloc());
    if (!outputs || !inputs) throw std::bad_alloc();
    outputs->name = av_strdup("in");
    outputs->filter_ctx = s.source;
    inputs->name = av_strdup("out");
    inputs->filter_ctx = s.sink;
    AVFilterInOut* raw_inputs = inputs.release();
    AVFilterInOut* raw_outputs = outputs.release();
    const int parsed = avfilter_graph_parse_ptr(s.graph.get(), filters.c_str(), &raw_inputs, &raw_outputs, nullptr);
    inputs.reset(raw_inputs);
    outputs.reset(raw_outputs);
    check(parsed, "cannot build the GIF filters");
    check(avfilter_graph_config(s.graph.get(), nullptr), "cannot configure the GIF filters");
    s.open_encoder();
}

GifEncoder::~GifEncoder() = default;

void GifEncoder::add(FrameView frame) {
    State& s = *state_;
    if (frame.width != s.width || frame.height != s.height) throw std::invalid_argument("a frame of another size");
    // The graph keeps a reference to what it is given until it has scaled it: hand it its own copy.
    FramePtr copy = allocate_frame(AV_PIX_FMT_RGB32, frame.width, frame.height);
    const std::uint8_t* source[4] = {reinterpret_cast<const std::uint8_t*>(frame.pixels), nullptr, nullptr, nullptr};
    const int stride[4] = {frame.width * 4, 0, 0, 0};
    av_image_copy(copy->data, copy->linesize, source, stride, AV_PIX_FMT_RGB32, frame.width, frame.height);
    copy->pts = s.next_pts++;
    check(av_buffersrc_add_frame_flags(s.source, copy.get(), AV_BUFFERSRC_FLAG_PUSH), "the GIF filters failed");
    s.drain_filter();
}

std::string GifEncoder::finish() {
    State& s = *state_;
    check(av_buffersrc_add_frame_flags(s.source, nullptr, 0), "the GIF filters failed");  // end of stream
    s.drain_filter();
    encode(s.codec.get(), s.stream, s.muxer.format(), nullptr, s.packet.get(), [](AVPacket*) {});
    check(av_write_trailer(s.muxer.format()), "cannot finish the GIF");
    return s.muxer.take();
}

}  // namespace equibal::render
