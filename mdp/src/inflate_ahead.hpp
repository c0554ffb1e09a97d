// Internal: a gzip file inflated on a second thread, a few blocks ahead of the LineReader that parses it —
// the two overlap (zlib's inflate was half of reading wlan5_TTM10_k2's 11.7 MB .tra.gz). Same bytes, same order.
#pragma once

#include <zlib.h>

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

namespace carepath::mdp::detail {

/// What one read gave: `got` bytes (0 at the end, -1 on an error), and zlib's code and message when
/// `got` <= 0 (as gzerror reports them; the message lives while the file is open and not read again).
struct BlockRead {
  int got = 0;
  int code = Z_OK;
  const char* message = "";
};

/// Reads `room` bytes (or what is left) of `file` as gzread does, with gzerror's code and message at the end.
/// Allocates nothing, so that the worker thread below cannot throw.
inline BlockRead read_gz_block(gzFile file, char* into, unsigned room) noexcept {
  BlockRead r;
  r.got = gzread(file, into, room);
  if (r.got <= 0) {
    const char* message = gzerror(file, &r.code);
    if (message != nullptr) r.message = message;
  }
  return r;
}

/// Owns the reads of an open gzFile from construction on: a worker thread gzreads it into a ring of
/// kSlots blocks of kBlockBytes, and read() hands the bytes on in order. The worker stops at the end, at
/// an error (handed on by read() after every byte before it) or when the object is destroyed, which must
/// be before the file is closed. The bytes are gzread's; where zlib finds an error, the text it drops
/// with it is the one read's, whose size differs from a caller's own gzread calls.
class InflateAhead {
 public:
  static constexpr unsigned kBlockBytes = 1u << 18;
  static constexpr std::size_t kSlots = 4;

  explicit InflateAhead(gzFile file) : file_(file) {
    for (Slot& slot : slots_) slot.data.resize(kBlockBytes);
    worker_ = std::thread([this] { run(); });
  }
  ~InflateAhead() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    slot_freed_.notify_one();
    worker_.join();
  }
  InflateAhead(const InflateAhead&) = delete;
  InflateAhead& operator=(const InflateAhead&) = delete;

  /// Up to `room` bytes into `into`, fewer only where the file ends or an error follows them; at the
  /// end (or the error) got <= 0 with zlib's code and message, as read_gz_block gives them.
  BlockRead read(char* into, unsigned room) {
    unsigned copied = 0;
    while (copied < room) {
      Slot& slot = slots_[next_ % kSlots];
      {
        std::unique_lock lock(mutex_);
        slot_filled_.wait(lock, [&] { return filled_ > next_; });
      }
      if (slot.read.got <= 0) {  // the end, or an error: after the bytes before it
        if (copied > 0) break;
        return slot.read;
      }
      const auto take = std::min(room - copied, static_cast<unsigned>(slot.read.got) - offset_);
      std::memcpy(into + copied, slot.data.data() + offset_, take);
      copied += take;
      offset_ += take;
      if (offset_ == static_cast<unsigned>(slot.read.got)) {
        offset_ = 0;
        {
          const std::lock_guard lock(mutex_);
          ++next_;
        }
        slot_freed_.notify_one();
      }
    }
    return BlockRead{static_cast<int>(copied), Z_OK, ""};
  }

 private:
  struct Slot {
    std::vector<char> data;
    BlockRead read;
  };

  void run() {
    for (std::size_t k = 0;; ++k) {
      {
        std::unique_lock lock(mutex_);
        slot_freed_.wait(lock, [&] { return stopping_ || k < next_ + kSlots; });
        if (stopping_) return;
      }
      Slot& slot = slots_[k % kSlots];  // the reader is done with it (k < next_ + kSlots)
      slot.read = read_gz_block(file_, slot.data.data(), kBlockBytes);
      {
        const std::lock_guard lock(mutex_);
        filled_ = k + 1;
      }
      slot_filled_.notify_one();
      if (slot.read.got <= 0) return;
    }
  }

  gzFile file_;
  std::array<Slot, kSlots> slots_;
  std::mutex mutex_;
  std::condition_variable slot_filled_, slot_freed_;
  std::size_t filled_ = 0;  // slots written by the worker (guarded by mutex_)
  std::size_t next_ = 0;    // the slot the reader takes from (guarded by mutex_ where the worker reads it)
  unsigned offset_ = 0;     // the reader's place in that slot
  bool stopping_ = false;
  std::thread worker_;  // last: started once everything it uses is built
};

}  // namespace carepath::mdp::detail
