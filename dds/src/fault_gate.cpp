#include "swarm/dds/fault_gate.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <queue>
#include <thread>

namespace swarm::dds {
namespace {
std::mutex g_mutex;
std::shared_ptr<const faults::ProcessFaults> g_faults;
std::atomic<bool> g_active{false};

double now_wall_s() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

// Delayed writes, oldest due first, on one thread started on first use.
class Timer {
 public:
  void add(std::chrono::steady_clock::time_point due, std::function<void()> f) {
    std::lock_guard lock(m_);
    if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
    q_.push({due, seq_++, std::move(f)});
    cv_.notify_one();
  }
  ~Timer() {
    {
      std::lock_guard lock(m_);
      stop_ = true;
      cv_.notify_one();
    }
    if (thread_.joinable()) thread_.join();
  }

 private:
  struct Item {
    std::chrono::steady_clock::time_point due;
    std::uint64_t seq;
    std::function<void()> f;
    bool operator>(const Item& o) const { return due != o.due ? due > o.due : seq > o.seq; }
  };
  void run() {
    std::unique_lock lock(m_);
    while (!stop_) {
      if (q_.empty()) {
        cv_.wait(lock);
        continue;
      }
      const auto due = q_.top().due;
      if (std::chrono::steady_clock::now() < due) {
        cv_.wait_until(lock, due);
        continue;
      }
      auto f = q_.top().f;
      q_.pop();
      lock.unlock();
      f();  // a writer deleted meanwhile makes this write fail quietly
      lock.lock();
    }
  }
  std::mutex m_;
  std::condition_variable cv_;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q_;
  std::uint64_t seq_ = 0;
  bool stop_ = false;
  std::thread thread_;
};
Timer& timer() {
  static Timer t;
  return t;
}
}  // namespace

void set_process_faults(std::shared_ptr<const faults::ProcessFaults> pf) {
  std::lock_guard lock(g_mutex);
  const bool active = pf && !pf->rules.empty();
  g_faults = std::move(pf);
  g_active.store(active, std::memory_order_relaxed);
}

std::shared_ptr<const faults::ProcessFaults> process_faults() {
  std::lock_guard lock(g_mutex);
  return g_faults;
}

namespace detail {
bool faults_active() { return g_active.load(std::memory_order_relaxed); }

faults::Decision decide_write(const char* topic, std::optional<msg::AgentId> sender, std::optional<msg::Step> step,
                              std::uint64_t seq) {
  const auto pf = process_faults();
  if (!pf) return {};
  return faults::on_write(*pf, faults::SampleInfo{topic, sender, step, seq, now_wall_s()});
}

bool ignore_read(const char* topic, std::optional<msg::AgentId> sender, std::optional<msg::Step> step) {
  const auto pf = process_faults();
  if (!pf) return false;
  return faults::ignore_on_read(*pf, faults::SampleInfo{topic, sender, step, 0, now_wall_s()});
}

void defer(double delay_ms, std::function<void()> write) {
  timer().add(
      std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<std::int64_t>(delay_ms * 1000.0)),
      std::move(write));
}
}  // namespace detail

}  // namespace swarm::dds
