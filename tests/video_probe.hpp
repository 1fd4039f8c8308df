#pragma once
// Reads a video file back with libavformat/libavcodec, independently of the encoders under test: what the
// container says (codec, size, colour tags, duration) and every decoded frame as RGB32.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

namespace equibal::test {

struct DecodedVideo {
    std::string codec;
    int width = 0, height = 0;
    AVPixelFormat pixel_format = AV_PIX_FMT_NONE;
    AVColorPrimaries primaries = AVCOL_PRI_UNSPECIFIED;
    AVColorTransferCharacteristic transfer = AVCOL_TRC_UNSPECIFIED;
    AVColorSpace matrix = AVCOL_SPC_UNSPECIFIED;
    AVColorRange range = AVCOL_RANGE_UNSPECIFIED;
    double duration = 0.0;  // [s]: the end of the last packet (pts + duration), from the packets
    std::vector<double> packet_durations;  // [s]
    std::vector<std::vector<std::uint32_t>> frames;  // RGB32, top row first

    std::uint32_t pixel(std::size_t frame, int x, int y) const {
        return frames[frame][static_cast<std::size_t>(y * width + x)];
    }
};

inline DecodedVideo decode_video(const std::filesystem::path& path) {
    DecodedVideo video;
    AVFormatContext* format = nullptr;
    if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0)
        throw std::runtime_error("cannot open " + path.string());
    struct Closer {
        AVFormatContext*& f;
        ~Closer() { avformat_close_input(&f); }
    } close_format{format};
    if (avformat_find_stream_info(format, nullptr) < 0) throw std::runtime_error("no stream info");
    const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (index < 0) throw std::runtime_error("no video stream");
    AVStream* stream = format->streams[index];
    const AVCodecParameters* p = stream->codecpar;
    video.codec = avcodec_get_name(p->codec_id);
    video.width = p->width;
    video.height = p->height;
    video.pixel_format = static_cast<AVPixelFormat>(p->format);
    video.primaries = p->color_primaries;
    video.transfer = p->color_trc;
    video.matrix = p->color_space;
    video.range = p->color_range;

    const AVCodec* decoder = avcodec_find_decoder(p->codec_id);
    AVCodecContext* codec = avcodec_alloc_context3(decoder);
    struct CodecCloser {
        AVCodecContext*& c;
        ~CodecCloser() { avcodec_free_context(&c); }
    } close_codec{codec};
    avcodec_parameters_to_context(codec, p);
    if (avcodec_open2(codec, decoder, nullptr) < 0) throw std::runtime_error("cannot open the decoder");

    AVPacket* packet = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    SwsContext* to_rgb = nullptr;
    auto take_frames = [&] {
        while (avcodec_receive_frame(codec, frame) == 0) {
            if (to_rgb == nullptr) {
                to_rgb = sws_getContext(frame->width, frame->height, static_cast<AVPixelFormat>(frame->format),
                                        frame->width, frame->height, AV_PIX_FMT_RGB32, SWS_POINT, nullptr, nullptr,
                                        nullptr);
                // Decode with the matrix and range the file declares.
                const bool bt709 = frame->colorspace == AVCOL_SPC_BT709;
                const int* table = sws_getCoefficients(bt709 ? SWS_CS_ITU709 : SWS_CS_DEFAULT);
                sws_setColorspaceDetails(to_rgb, table, frame->color_range == AVCOL_RANGE_JPEG, table, 1, 0, 1 << 16,
                                         1 << 16);
            }
            std::vector<std::uint32_t> rgb(static_cast<std::size_t>(frame->width * frame->height));
            std::uint8_t* out[1] = {reinterpret_cast<std::uint8_t*>(rgb.data())};
            const int stride[1] = {frame->width * 4};
            sws_scale(to_rgb, frame->data, frame->linesize, 0, frame->height, out, stride);
            video.frames.push_back(std::move(rgb));
            av_frame_unref(frame);
        }
    };
    double end = 0.0;
    while (av_read_frame(format, packet) == 0) {
        if (packet->stream_index == index) {
            const double tb = av_q2d(stream->time_base);
            video.packet_durations.push_back(static_cast<double>(packet->duration) * tb);
            end = std::max(end, static_cast<double>(packet->pts + packet->duration) * tb);
            avcodec_send_packet(codec, packet);
            take_frames();
        }
        av_packet_unref(packet);
    }
    avcodec_send_packet(codec, nullptr);
    take_frames();
    video.duration = end - (stream->start_time != AV_NOPTS_VALUE ? static_cast<double>(stream->start_time) * av_q2d(stream->time_base) : 0.0);
    sws_freeContext(to_rgb);
    av_frame_free(&frame);
    av_packet_free(&packet);
    return video;
}

}  // namespace equibal::test
