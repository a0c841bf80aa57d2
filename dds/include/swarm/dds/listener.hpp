#pragma once
// Taking samples where they arrive. A DataListener runs one callback in the thread that put a
// sample into one of its readers: Cyclone's receive thread, which delivers a sample of an in-sync
// writer synchronously (Internal/SynchronousDeliveryPriorityThreshold 0, the default). No
// application thread is woken in between, which is what ddsperf's "listener" mode does and what a
// WaitSet cannot: a wait set's thread is woken by the receive thread, one futex hand-off each way
// of a round trip (docs/ARCHITECTURE.md, "The critical path").
//
// The callback runs under the listener's lock (lock()), which the owner's own threads hold while
// they touch what the callback touches: so the callback never runs beside the owner's code, from
// whichever of Cyclone's threads it comes. A sample that arrives while another thread holds the
// lock is not waited for inside Cyclone's callback: it is noted, and its callback runs when the
// holder lets go (in the holder's thread, still under the lock). So no thread ever blocks on the
// lock inside Cyclone: Cyclone serialises the callbacks of each reader, and a holder whose own
// write delivers at once to a local reader of this listener (Cyclone delivers to a local reader
// inside dds_write) would otherwise wait for that reader's running callback, which would wait for
// the holder's lock. The same holds for the holder's own writes: their callbacks run when it lets
// go, not inside the write. The callback may take from any reader and write to any writer; it must
// not block for long (while it runs, that receive thread delivers nothing else, acknowledgements
// included).
#include <dds/dds.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "swarm/dds/entity.hpp"

namespace swarm::dds {

class DataListener {
 public:
  // The lock the callback runs under (BasicLockable: std::unique_lock, std::condition_variable_any).
  class Lock {
   public:
    void lock();
    void unlock();  // runs the callbacks deferred while this thread held it, then lets go

   private:
    friend class DataListener;
    explicit Lock(DataListener& l) : l_(l) {}
    DataListener& l_;
  };

  // on_data(reader): data (or an instance state change) is available on `reader`.
  explicit DataListener(std::function<void(dds_entity_t reader)> on_data);
  DataListener(const DataListener&) = delete;
  DataListener& operator=(const DataListener&) = delete;
  ~DataListener();

  // A sample already in the reader raises no callback until the next one arrives: take it
  // after attaching.
  // Not a reader a pack shares (Sharing::pack): its views take from wait sets.
  template <typename M, typename T>
  void attach(Reader<M, T>& r) {
    if (r.shared_guard())
      throw std::logic_error("a DataListener takes from a reader of its own, not a pack's shared one");
    attach_reader(r.get());
  }
  // Stops the callbacks: returns once Cyclone runs none, and Cyclone calls none afterwards (what
  // was noted before runs when the holder lets go). The owner calls it before its readers go.
  // Idempotent; the destructor calls it.
  void detach();
  // Readers attached and not yet detached.
  std::size_t attached() const { return readers_.size(); }
  Lock& lock() { return lock_; }

 private:
  static void on_data_available(dds_entity_t reader, void* arg);
  void attach_reader(dds_entity_t reader);
  void run_noted();    // under mu_: the callbacks of the readers noted so far
  void run_if_free();  // takes mu_ if no one holds it and runs what is noted, until none is
  bool noted_empty();
  std::function<void(dds_entity_t)> on_data_;
  dds_listener_t* listener_ = nullptr;
  std::vector<dds_entity_t> readers_;
  std::mutex mu_;
  std::atomic<std::thread::id> holder_{};  // the thread that holds mu_, if any
  std::mutex noted_mu_;                    // (never held while a callback runs)
  std::vector<dds_entity_t> noted_;        // readers with data whose callback has not run yet
  Lock lock_{*this};
};

}  // namespace swarm::dds
