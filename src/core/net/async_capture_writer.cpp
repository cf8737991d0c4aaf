#include "async_capture_writer.h"

#include "core/net/frame_info.h"
#include "core/net/record_queue.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace axis {

namespace {
constexpr int kIdleSleepMs = 2; // the writer's wait for more chunks
enum : uint8_t { kOpening, kOpen, kFinished };
} // namespace

struct AsyncCaptureWriter::Shared {
    RecordQueue queue;
    std::thread thread;
    std::atomic<uint8_t> state{kOpening};
    std::atomic<bool> finish{false}, abandon{false}, exited{false};
    std::atomic<uint64_t> chunks{0}, bytes{0}, dropped{0}; // written by the writer thread
    std::atomic<uint64_t> refused{0};                      // written by the producer
    mutable std::mutex mutex;                              // guards path, error, attempt
    std::condition_variable exited_cv;
    std::string path, error;
    std::string trying; // the path being opened
    uint32_t attempt = 0;

    void set_error(const std::string& why) {
        std::lock_guard<std::mutex> lock(mutex);
        if (error.empty()) {
            error = why;
        }
    }

    // Thread note: the writer thread.
    void run(const PathFor& path_for, uint32_t max_attempts, CaptureTransport transport, CaptureCreate how) {
        CaptureWriter w;
        std::string why, last;
        bool opened = false;
        for (uint32_t a = 0; a < max_attempts && !abandon.load(); ++a) {
            last = path_for(a);
            {
                std::lock_guard<std::mutex> lock(mutex);
                trying = last;
            }
            if (w.open(last, transport, &why, how)) {
                std::lock_guard<std::mutex> lock(mutex);
                path = last;
                attempt = a;
                opened = true;
                break;
            }
            if (!(how == CaptureCreate::New && w.exists())) {
                break;
            }
            why = "every name up to '" + last + "' exists";
        }
        if (!opened) {
            set_error(why);
        } else {
            state.store(kOpen);
            FrameInfo info;
            std::vector<uint8_t> chunk;
            chunk.reserve(1 << 16);
            while (!abandon.load(std::memory_order_relaxed)) {
                const bool finishing = finish.load(std::memory_order_acquire);
                if (queue.pop(info, chunk)) {
                    if (!w.failed() && w.write(info.receive_ns, 0, 0, chunk.data(), chunk.size())) {
                        chunks.fetch_add(1, std::memory_order_relaxed);
                        bytes.fetch_add(chunk.size(), std::memory_order_relaxed);
                    } else {
                        dropped.fetch_add(1, std::memory_order_relaxed);
                        set_error(w.error());
                    }
                    continue;
                }
                if (finishing) {
                    break; // everything pushed before finish() is written
                }
                if (!w.flush_if_due(monotonic_ns())) {
                    set_error(w.error());
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(kIdleSleepMs));
            }
            if (abandon.load()) {
                dropped.fetch_add(queue.frames());
            }
            if (!w.close(&why)) {
                set_error(why);
            }
        }
        state.store(kFinished);
        {
            std::lock_guard<std::mutex> lock(mutex);
            exited.store(true);
        }
        exited_cv.notify_all();
    }
};

AsyncCaptureWriter::AsyncCaptureWriter() = default;

AsyncCaptureWriter::~AsyncCaptureWriter() {
    if (active()) {
        finish_within(kCloseGraceMs / 4, kCloseGraceMs);
    }
    reset();
}

bool AsyncCaptureWriter::start(PathFor path_for, uint32_t max_attempts, CaptureTransport transport,
                               CaptureCreate how, std::string* error, size_t queue_frames) {
    if (active()) {
        if (error) {
            *error = "a capture is already being written";
        }
        return false;
    }
    if (blocked()) {
        if (error) {
            *error = "the previous capture's writer is still blocked on '" + abandoned_path_ + "'";
        }
        return false;
    }
    reset();
    stuck_.reset();
    auto s = std::make_shared<Shared>();
    s->queue.reset(queue_frames, false); // the bound is in frames (kCaptureQueueFrames)
    run_ = s;
    s->thread = std::thread([s, path_for = std::move(path_for), max_attempts, transport, how] {
        s->run(path_for, max_attempts, transport, how);
    });
    return true;
}

bool AsyncCaptureWriter::push(int64_t time_ns, const uint8_t* data, size_t size) {
    if (!run_ || abandoned_ || run_->finish.load(std::memory_order_relaxed) ||
        run_->state.load(std::memory_order_relaxed) == kFinished) {
        return false;
    }
    FrameInfo info;
    info.receive_ns = time_ns;
    if (!run_->queue.push(info, data, size)) {
        run_->refused.fetch_add(1, std::memory_order_relaxed);
        return false;
    }
    return true;
}

void AsyncCaptureWriter::finish() {
    if (run_ && !abandoned_) {
        run_->finish.store(true, std::memory_order_release);
    }
}

bool AsyncCaptureWriter::finish_within(int stall_ms, int total_ms) {
    if (!run_ || abandoned_) {
        return !abandoned_;
    }
    finish();
    using clock = std::chrono::steady_clock;
    const auto until = clock::now() + std::chrono::milliseconds(total_ms);
    auto stalled_since = clock::now();
    uint64_t seen = run_->chunks.load();
    std::unique_lock<std::mutex> lock(run_->mutex);
    while (!run_->exited.load()) {
        const auto now = clock::now();
        const uint64_t chunks = run_->chunks.load();
        if (chunks != seen) {
            seen = chunks;
            stalled_since = now;
        }
        if (now >= until || now - stalled_since >= std::chrono::milliseconds(stall_ms)) {
            lock.unlock();
            abandon();
            return false;
        }
        run_->exited_cv.wait_for(lock, std::chrono::milliseconds(5));
    }
    lock.unlock();
    run_->thread.join();
    return true;
}

void AsyncCaptureWriter::abandon() {
    if (!run_ || abandoned_) {
        return;
    }
    if (run_->exited.load()) {
        if (run_->thread.joinable()) {
            run_->thread.join();
        }
        return;
    }
    run_->abandon.store(true);
    run_->thread.detach();
    abandoned_ = true;
    {
        std::lock_guard<std::mutex> lock(run_->mutex);
        abandoned_path_ = run_->path.empty() ? run_->trying : run_->path;
    }
    stuck_ = run_;
}

void AsyncCaptureWriter::reset() {
    if (!run_) {
        return;
    }
    if (!abandoned_ && !run_->exited.load()) {
        abandon(); // never blocks the owner
    }
    if (run_->thread.joinable()) {
        run_->thread.join(); // exited: returns at once
    }
    run_.reset();
    abandoned_ = false;
}

bool AsyncCaptureWriter::active() const {
    return run_ && !abandoned_ && run_->state.load() != kFinished;
}

bool AsyncCaptureWriter::blocked() const {
    return stuck_ && !stuck_->exited.load();
}

uint64_t AsyncCaptureWriter::lost() const {
    return run_ ? run_->refused.load() + run_->dropped.load() : 0;
}

AsyncCaptureWriter::Status AsyncCaptureWriter::status() const {
    Status st;
    if (!run_) {
        return st;
    }
    const Shared& s = *run_;
    const uint8_t state = s.state.load();
    if (abandoned_) {
        st.state = State::Abandoned;
    } else if (state == kFinished) {
        st.state = State::Finished;
    } else if (s.finish.load()) {
        st.state = State::Finishing;
    } else {
        st.state = state == kOpen ? State::Open : State::Opening;
    }
    {
        std::lock_guard<std::mutex> lock(s.mutex);
        st.path = s.path;
        st.error = s.error;
        st.attempt = s.attempt;
    }
    st.chunks = s.chunks.load();
    st.bytes = s.bytes.load();
    st.lost = s.refused.load() + s.dropped.load();
    st.queued = s.queue.frames();
    return st;
}

} // namespace axis
