#include "animation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "animation_encoders.hpp"

namespace equibal::render {
namespace {

struct FrameBuffer {
    int index = -1;
    std::vector<std::uint32_t> pixels;
};
using SharedFrame = std::shared_ptr<const FrameBuffer>;

// Buffers the renderer fills and the encoders share; a buffer comes back when its last user lets it go.
class BufferPool {
public:
    BufferPool(int count, std::size_t pixels) {
        for (int k = 0; k < count; ++k) {
            auto buffer = std::make_unique<FrameBuffer>();
            buffer->pixels.resize(pixels);
            free_.push_back(std::move(buffer));
        }
    }
    // Waits for a free buffer.
    std::unique_ptr<FrameBuffer> take() {
        std::unique_lock lock(mutex_);
        returned_.wait(lock, [&] { return !free_.empty(); });
        auto buffer = std::move(free_.back());
        free_.pop_back();
        return buffer;
    }
    // Shares a filled buffer; it returns to the pool when the last copy is dropped.
    SharedFrame share(std::unique_ptr<FrameBuffer> buffer) {
        return SharedFrame(buffer.release(), [this](const FrameBuffer* b) {
            std::lock_guard lock(mutex_);
            free_.emplace_back(const_cast<FrameBuffer*>(b));
            returned_.notify_one();
        });
    }

private:
    std::mutex mutex_;
    std::condition_variable returned_;
    std::vector<std::unique_ptr<FrameBuffer>> free_;
};

// One encoder on its own thread, fed through a queue; nullptr in the queue ends the stream.
class EncoderThread {
public:
    using Consume = std::function<void(const FrameBuffer&)>;
    using Finish = std::function<void()>;

    EncoderThread(Consume consume, Finish finish, std::function<void()> notify)
        : consume_(std::move(consume)), finish_(std::move(finish)), notify_(std::move(notify)),
          thread_([this] { run(); }) {}
    ~EncoderThread() {
        if (thread_.joinable()) {
            end();
            thread_.join();
        }
    }

    void push(SharedFrame frame) {
        std::lock_guard lock(mutex_);
        queue_.push_back(std::move(frame));
        ready_.notify_one();
    }
    // The end of the stream: the thread finishes its file after the frames before it.
    void end() { push(nullptr); }
    void wait() {
        if (thread_.joinable()) thread_.join();
    }
    int done() const { return done_.load(); }
    bool finished() const { return finished_.load(); }
    bool failed() const { return failed_.load(); }
    std::exception_ptr error() const { return error_; }

private:
    void run() {
        for (;;) {
            SharedFrame frame;
            {
                std::unique_lock lock(mutex_);
                ready_.wait(lock, [&] { return !queue_.empty(); });
                frame = std::move(queue_.front());
                queue_.pop_front();
            }
            if (!frame) break;
            // After a failure, keep taking frames (and dropping them) so that the renderer never waits for a
            // buffer this thread holds.
            if (!failed_) {
                try {
                    consume_(*frame);
                } catch (...) {
                    error_ = std::current_exception();
                    failed_ = true;
                }
            }
            frame.reset();
            ++done_;
            notify_();
        }
        if (!failed_) {
            try {
                finish_();
            } catch (...) {
                error_ = std::current_exception();
                failed_ = true;
            }
        }
        finished_ = true;
        notify_();
    }

    Consume consume_;
    Finish finish_;
    std::function<void()> notify_;
    std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<SharedFrame> queue_;
    std::atomic<int> done_{0};
    std::atomic<bool> finished_{false}, failed_{false};
    std::exception_ptr error_;
    std::thread thread_;  // last: it starts once everything it uses exists
};

}  // namespace

std::string frame_file_name(int frame) { return fmt::format("frames/frame_{:04d}.png", frame); }

bool is_frame_file_name(std::string_view name) {
    constexpr std::string_view prefix = "frame_", suffix = ".png";
    if (!name.starts_with(prefix) || !name.ends_with(suffix)) return false;
    const std::string_view digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    return digits.size() >= 4 && std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
}

AnimationFiles render_animation(FrameRenderer& renderer, const EncoderSettings& settings,
                                const ProgressCallback& progress) {
    const AnimationScene& scene = renderer.scene();
    const int width = scene.width(), height = scene.height(), total = scene.frames();
    AnimationFiles files;
    if (settings.png_frames && !settings.png_sink) files.frames.resize(static_cast<std::size_t>(total));

    // The encoders exist before any thread starts, so that a bad setting fails here, on this thread.
    std::unique_ptr<Mp4Encoder> mp4;
    std::unique_ptr<GifEncoder> gif;
    if (settings.mp4) mp4 = std::make_unique<Mp4Encoder>(width, height, settings.fps);
    if (settings.gif) gif = std::make_unique<GifEncoder>(width, height, settings.fps, settings.gif_width);

    std::mutex progress_mutex;
    std::condition_variable changed;
    auto notify = [&] {
        std::lock_guard lock(progress_mutex);
        changed.notify_all();
    };
    const int buffers = std::max(2, settings.buffers);
    BufferPool pool(buffers, static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    std::vector<std::unique_ptr<EncoderThread>> encoders;
    if (settings.png_frames)
        encoders.push_back(std::make_unique<EncoderThread>(
            [&](const FrameBuffer& f) {
                std::string png = encode_png({f.pixels.data(), width, height}, settings.png_level);
                if (settings.png_sink)
                    settings.png_sink(f.index, std::move(png));
                else
                    files.frames[static_cast<std::size_t>(f.index)] = std::move(png);
            },
            [] {}, notify));
    if (mp4)
        encoders.push_back(std::make_unique<EncoderThread>(
            [&](const FrameBuffer& f) { mp4->add({f.pixels.data(), width, height}); },
            [&] { files.mp4 = mp4->finish(); }, notify));
    if (gif)
        encoders.push_back(std::make_unique<EncoderThread>(
            [&](const FrameBuffer& f) { gif->add({f.pixels.data(), width, height}); },
            [&] { files.gif = gif->finish(); }, notify));

    auto state = [&](int rendered) {
        Progress p{rendered, total, total, true};
        for (const auto& e : encoders) {
            p.encoded = std::min(p.encoded, e->done());
            p.finishing = p.finishing && e->done() == total;
        }
        if (encoders.empty()) p.encoded = rendered;
        return p;
    };
    auto any_failed = [&] {
        return std::any_of(encoders.begin(), encoders.end(), [](const auto& e) { return e->failed(); });
    };

    int rendered = 0;
    try {
        // The GIF's palette from a sample, before the stream (no encoder thread has a frame yet).
        if (gif && settings.gif_palette_sample > 0) {
            const int sample = std::min(total, settings.gif_palette_sample);
            std::unique_ptr<FrameBuffer> buffer = pool.take();
            for (int i = 0; i < sample; ++i) {
                const int k = static_cast<int>(static_cast<long long>(i) * total / sample);
                renderer.render(k, buffer->pixels.data());
                gif->add_palette_sample({buffer->pixels.data(), width, height});
            }
            pool.share(std::move(buffer));  // back to the pool
        }
        for (int k = 0; k < total && !any_failed(); ++k) {
            std::unique_ptr<FrameBuffer> buffer = pool.take();
            buffer->index = k;
            renderer.render(k, buffer->pixels.data());
            const SharedFrame frame = pool.share(std::move(buffer));
            for (const auto& e : encoders) e->push(frame);
            rendered = k + 1;
            if (progress) progress(state(rendered));
        }
    } catch (...) {
        for (const auto& e : encoders) e->end();
        for (const auto& e : encoders) e->wait();
        throw;
    }
    for (const auto& e : encoders) e->end();
    // Report while the encoders catch up and finish, then collect their threads.
    for (;;) {
        const bool all_finished =
            std::all_of(encoders.begin(), encoders.end(), [](const auto& e) { return e->finished(); });
        if (all_finished) break;
        std::unique_lock lock(progress_mutex);
        changed.wait_for(lock, std::chrono::milliseconds(100));
        lock.unlock();
        if (progress) progress(state(rendered));
    }
    for (const auto& e : encoders) e->wait();
    for (const auto& e : encoders)
        if (e->error()) std::rethrow_exception(e->error());
    if (progress) progress(state(rendered));
    return files;
}

}  // namespace equibal::render
