#include "render/video_queue.h"

#include <algorithm>
#include <chrono>

namespace render {

VideoQueue::VideoQueue(VideoWriter& writer, int capacity)
    : writer_(writer), capacity_(static_cast<std::size_t>(std::max(1, capacity))) {
  thread_ = std::thread([this] { run(); });
}

VideoQueue::~VideoQueue() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
    frames_.clear();
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void VideoQueue::rethrow() {
  if (error_) std::rethrow_exception(error_);
}

void VideoQueue::push(cv::Mat frame) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return error_ || frames_.size() < capacity_; });
  rethrow();
  frames_.push_back(std::move(frame));
  lock.unlock();
  changed_.notify_all();
}

void VideoQueue::close() {
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return error_ || (frames_.empty() && !writing_); });
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
  rethrow();
  writer_.close();
}

double VideoQueue::encodeSeconds() const {
  std::lock_guard lock(mutex_);
  return encode_seconds_;
}

void VideoQueue::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return closing_ || !frames_.empty(); });
    if (frames_.empty() || error_) return;  // closing with nothing left, or after a failure
    cv::Mat frame = std::move(frames_.front());
    frames_.pop_front();
    writing_ = true;
    lock.unlock();
    changed_.notify_all();
    const auto t0 = std::chrono::steady_clock::now();
    std::exception_ptr error;
    try {
      writer_.write(frame);
    } catch (...) {
      error = std::current_exception();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    lock.lock();
    writing_ = false;
    encode_seconds_ += seconds;
    if (error) error_ = error;
    changed_.notify_all();
  }
}

}  // namespace render
