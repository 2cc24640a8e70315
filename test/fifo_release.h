#pragma once
// For the gtests of readers handed a FIFO (test_map_loader, test_policy_file, test_experiment):
// a reader that opens the FIFO blocks until a writer comes. ReleaseFifoLater opens and closes
// the FIFO for writing after 2 s, so that such a reader fails its test instead of hanging it;
// it stops (and does nothing) once destroyed.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

namespace mrg_test {

class ReleaseFifoLater {
 public:
  explicit ReleaseFifoLater(const std::string& fifo)
      : writer_([this, fifo] {
          for (int i = 0; i < 200 && !done_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
          for (int i = 0; i < 100 && !done_; ++i) {
            const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
            if (fd >= 0) {
              ::close(fd);
              return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
        }) {}
  ~ReleaseFifoLater() {
    done_ = true;
    writer_.join();
  }
  ReleaseFifoLater(const ReleaseFifoLater&) = delete;
  ReleaseFifoLater& operator=(const ReleaseFifoLater&) = delete;

 private:
  std::atomic<bool> done_{false};
  std::thread writer_;
};

}  // namespace mrg_test
