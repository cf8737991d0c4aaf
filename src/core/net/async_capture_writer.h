// A capture written off the caller's thread: CaptureWriter (capture_file.h) on a thread of its
// own, fed through a bounded lossless queue (RecordQueue). The caller (a streaming or network
// thread) never waits for the disk: push() copies the bytes into the queue or, when the queue is
// full because the disk (a FIFO nobody reads, a hung share) does not keep up, refuses them and
// counts them as lost, so loss is never silent. The open itself runs on the writer thread too,
// as it can block as long as a write.
//
// A writer that stays blocked is abandoned: finish() waits a bounded time, then the thread is
// left to end on its own (it owns everything it touches) and the owner goes on. At most one
// writer thread exists per AsyncCaptureWriter: while an abandoned one is still blocked, start()
// refuses, so memory and threads stay bounded whatever a peer asks for.
//
// Thread note: every method is called from one owner thread (the producer); the writer thread
// is internal.
#pragma once

#include "core/io/capture_file.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace axis {

// Frames (of about 1.5 KB) the queue holds before the writer is counted as not keeping up: about
// 6 MB, 17 s of one 240 Hz avatar. The one home of this bound.
constexpr size_t kCaptureQueueFrames = 4096;

class AsyncCaptureWriter {
  public:
    // Returns the path to try for attempt 0, 1, 2, ...; called on the writer thread, so it
    // must only compute. With CaptureCreate::New, a path that exists goes on to the next attempt.
    using PathFor = std::function<std::string(uint32_t attempt)>;

    enum class State : uint8_t {
        Idle,      // nothing started (or reset after finished)
        Opening,   // the writer thread is opening the file
        Open,      // recording; path() is the file
        Finishing, // finish() asked; the queue is being written out
        Finished,  // closed; ok() says whether every byte reached the file
        Abandoned, // gave up waiting for a blocked writer (the thread ends on its own)
    };

    struct Status {
        State state = State::Idle;
        std::string path;     // the file being (or that was) written; empty until opened
        std::string error;    // why it failed (open, write or close), empty when none
        uint32_t attempt = 0; // which attempt of PathFor was opened
        uint64_t chunks = 0;  // chunks written to the file
        uint64_t bytes = 0;   // payload bytes written
        uint64_t lost = 0;    // chunks refused by push() (queue full) or not written (failure)
        uint64_t queued = 0;  // chunks waiting in the queue
        bool ok() const { return error.empty() && lost == 0; }
    };

    AsyncCaptureWriter();
    // Finishes with a bounded wait (kCloseGraceMs), then abandons.
    ~AsyncCaptureWriter();
    AsyncCaptureWriter(const AsyncCaptureWriter&) = delete;
    AsyncCaptureWriter& operator=(const AsyncCaptureWriter&) = delete;

    // Starts the writer thread: it opens path_for(0), path_for(1), ... (max_attempts at most),
    // then writes what push() queued. False (with the reason) when a writer is already running
    // or an abandoned one is still blocked. queue_frames: see kCaptureQueueFrames.
    bool start(PathFor path_for, uint32_t max_attempts, CaptureTransport transport, CaptureCreate how,
               std::string* error = nullptr, size_t queue_frames = kCaptureQueueFrames);
    // Queues one chunk (never blocks, no allocation). False when it was refused and counted lost,
    // or nothing is running.
    bool push(int64_t time_ns, const uint8_t* data, size_t size);
    // Asks the writer to write out the queue and close. Returns at once; see status().
    void finish();
    // finish(), then waits until the file is closed: at most total_ms, and at most stall_ms
    // without a chunk written. Abandons a writer that did not finish; true when it finished.
    bool finish_within(int stall_ms, int total_ms);
    // Gives up on a running writer now (its thread closes the file when it unblocks).
    void abandon();
    // After Finished or Abandoned: back to Idle, so start() can be called again.
    void reset();

    bool active() const; // Opening, Open or Finishing
    // An abandoned writer thread has not ended yet (start() refuses meanwhile).
    bool blocked() const;
    Status status() const;
    // Status::lost alone (no copy of the strings: no allocation).
    uint64_t lost() const;

    static constexpr int kCloseGraceMs = 1000;

    struct Shared;

  private:
    std::shared_ptr<Shared> run_;   // the running (or finished) writer
    std::shared_ptr<Shared> stuck_; // an abandoned one that may still be blocked
    bool abandoned_ = false;
    std::string abandoned_path_;
};

} // namespace axis
