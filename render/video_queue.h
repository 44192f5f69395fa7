// Encoding beside rendering: frames pushed here are written to a VideoWriter by a thread of their
// own, through a bounded queue (the renderer waits when the encoder is `capacity` frames behind,
// so memory stays bounded). An error in the encoder is rethrown by the next push or by close().
// Frames are written in the order pushed; a cv::Mat pushed twice (a held frame) shares its pixels,
// so the caller must not modify a frame after pushing it.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "render/video_writer.h"

namespace render {

class VideoQueue {
 public:
  VideoQueue(VideoWriter& writer, int capacity = 4);
  ~VideoQueue();  // stops the encoder; frames still queued are dropped (close() was not called)
  VideoQueue(const VideoQueue&) = delete;
  VideoQueue& operator=(const VideoQueue&) = delete;

  void push(cv::Mat frame);
  // Waits for every pushed frame to be written, then closes the writer.
  void close();
  // Seconds the encoder thread spent writing frames.
  double encodeSeconds() const;

 private:
  void run();
  void rethrow();  // with the lock held

  VideoWriter& writer_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<cv::Mat> frames_;
  bool closing_ = false, writing_ = false;
  std::exception_ptr error_;
  double encode_seconds_ = 0;
  std::thread thread_;
};

}  // namespace render
